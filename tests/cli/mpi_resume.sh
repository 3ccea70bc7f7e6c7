#!/usr/bin/env bash
# A region run under mpirun (issue 14) that is stopped mid-way loses no finished point: rank 0
# journals every point as it arrives, says where they are and how to go on (at the start, since
# mpirun may drop a rank's last words while it ends the job, and again when stopped), and `--resume`
# (under mpirun or alone) reuses every one of them and ends where an uninterrupted run ends.
# Two ways to stop: Ctrl-C to mpirun (it sends SIGTERM to every rank), and a rank killed hard
# (SIGKILL to rank 2: mpirun names it and ends the others).
# Usage: mpi_resume.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mpi_resume.XXXXXX")"
mpirun_pid=""
trap '[[ -n "$mpirun_pid" ]] && kill -KILL "$mpirun_pid" 2> /dev/null; rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$SRC/tests/cli/lib/mpi.sh"
# Resolution 60: at 30 a whole run took 2 s on an idle machine, and it could finish between the
# 40th journalled point and the Ctrl-C that was meant to stop it.
ARGS=("$SRC/arms/seed-3r.yaml" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3
      --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 30 --alpha 339.44
      --x stiffness_scale:0.2:4 --y kp_scale:0.5:4 --resolution 60 --threads 1 --quiet)

# The reference: one process, uninterrupted.
"$EJTUNE" region "${ARGS[@]}" --out "$WORK/full" --json > "$WORK/full.json"

simulated_points() {  # the distinct finished simulated points of a journal
  "$PY" - "$1" <<'PYEOF'
import json, sys
points = set()
for line in open(sys.argv[1]).read().splitlines()[1:]:
    try:
        j = json.loads(line)
    except ValueError:
        continue  # a line cut short by the kill: that point was not finished
    if "simulated" in j:
        points.add((j["i"], j["j"]))
print(len(points))
PYEOF
}

# Starts region under mpirun -n 3 into DIR and waits until 40 simulated points are journalled.
start_and_wait() {
  local dir="$1"
  "${MPIRUN[@]}" -n 3 "$EJTUNE" region "${ARGS[@]}" --out "$dir" --json > "$dir.json" 2> "$dir.err" &
  mpirun_pid=$!
  for _ in $(seq 1 1200); do
    n=$(tail -n +2 "$dir/points.jsonl" 2>/dev/null | grep -c '"simulated"' || true)
    [[ "${n:-0}" -ge 40 ]] && return 0
    kill -0 "$mpirun_pid" 2> /dev/null || fail "the run ended before 40 points: $(cat "$dir.err")"
    sleep 0.05
  done
  fail "no 40 simulated points journalled in 60 s: $(cat "$dir.err")"
}

finish() {  # waits for mpirun; it must have failed (it was stopped)
  set +e
  wait "$mpirun_pid"
  local rc=$?
  set -e
  mpirun_pid=""
  [[ $rc -ne 0 ]] || fail "a stopped run exited 0"
}

# The resumed run reuses every kept point, runs only the rest, and matches the reference.
resume_and_check() {  # DIR KEPT RANKS
  local dir="$1" kept="$2" ranks="$3"
  if [[ $ranks -gt 1 ]]; then
    "${MPIRUN[@]}" -n "$ranks" "$EJTUNE" region "${ARGS[@]}" --resume "$dir" --json > "$dir-resumed.json" \
      2> "$dir-resumed.err" || fail "resuming $dir under mpirun: $(tail -5 "$dir-resumed.err")"
  else
    "$EJTUNE" region "${ARGS[@]}" --resume "$dir" --json > "$dir-resumed.json"
  fi
  "$PY" - "$WORK/full.json" "$dir-resumed.json" "$kept" <<'PYEOF' || fail "resumed run of $dir"
import json, sys
full, resumed, kept = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
sim = resumed["simulations"]
assert sim["reused"] == kept, (sim, kept)  # every finished point kept, none redone
assert sim["run"] + kept == full["simulations"]["used"], (sim, full["simulations"])
for key in ("theory", "static", "simulated"):
    assert resumed[key]["area"] == full[key]["area"], key
assert resumed["overlap"] == full["overlap"]
PYEOF
  # Everything but the simulation counts (reused and run differ by design, checked above).
  same_json "$WORK/full/region.json" "$dir/region.json" simulations || fail "resumed $dir: region.json differs"
}

# A journal that only rank 0 reads is refused there: every rank ends with exit 2, no rank hangs.
set +e
timeout 120 "${MPIRUN[@]}" -n 2 "$EJTUNE" region "${ARGS[@]}" --resume "$WORK/nothing-here" > /dev/null 2> "$WORK/bad.err"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "--resume of a missing journal under mpirun exits $rc, not 2: $(cat "$WORK/bad.err")"
grep -q -- "--resume" "$WORK/bad.err" || fail "the refusal does not name --resume: $(cat "$WORK/bad.err")"

# 1. Ctrl-C to mpirun.
start_and_wait "$WORK/int"
kill -INT "$mpirun_pid"
finish
grep -q -- "--resume $WORK/int" "$WORK/int.err" || fail "Ctrl-C: rank 0 does not say how to resume: $(cat "$WORK/int.err")"
[[ ! -e "$WORK/int/region.json" ]] || fail "an interrupted run wrote region.json"
kept_int=$(simulated_points "$WORK/int/points.jsonl")
[[ $kept_int -ge 40 ]] || fail "Ctrl-C: only $kept_int finished simulations kept"
resume_and_check "$WORK/int" "$kept_int" 2

# 2. Rank 2 killed hard.
start_and_wait "$WORK/kill"
rank2=""
for child in $(pgrep -P "$mpirun_pid"); do
  if tr '\0' '\n' < "/proc/$child/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=2"; then rank2=$child; fi
done
[[ -n "$rank2" ]] || fail "rank 2 not found among mpirun's children"
kill -KILL "$rank2"
finish
grep -q "rank 2" "$WORK/kill.err" || fail "the failure does not name rank 2: $(cat "$WORK/kill.err")"
grep -q -- "--resume $WORK/kill" "$WORK/kill.err" || fail "rank 2's death: no word of --resume: $(cat "$WORK/kill.err")"
kept_kill=$(simulated_points "$WORK/kill/points.jsonl")
[[ $kept_kill -ge 40 ]] || fail "kill: only $kept_kill finished simulations kept"
resume_and_check "$WORK/kill" "$kept_kill" 1

# 3. Rank 2 failing with an error (its memory held to 250 MB by ulimit -v: a simulation's
#    allocation fails with bad_alloc, or its threads cannot start) ends the run on every rank, and
#    rank 0 names rank 2 and says how to go on. Not for a sanitizer build (ASan cannot run under ulimit -v).
note3="not run (sanitizer build)"
if ! ldd "$EJTUNE" 2> /dev/null | grep libasan > /dev/null; then  # not grep -q: SIGPIPE + pipefail
  cat > "$WORK/rank2-limited.sh" <<'SH'
#!/usr/bin/env bash
if [[ "$OMPI_COMM_WORLD_RANK" == 2 ]]; then ulimit -v 250000; fi
exec "$@"
SH
  chmod +x "$WORK/rank2-limited.sh"
  set +e
  timeout 300 "${MPIRUN[@]}" -n 3 "$WORK/rank2-limited.sh" "$EJTUNE" region "${ARGS[@]}" --out "$WORK/task" \
    > /dev/null 2> "$WORK/task.err"
  rc=$?
  set -e
  if [[ $rc -eq 0 ]]; then
    note3="not reproduced (rank 2 had memory enough under ulimit -v 250000)"
  else
    grep -q "rank 2 failed" "$WORK/task.err" || fail "rank 2's failure is not named: $(cat "$WORK/task.err")"
    grep -q -- "--resume $WORK/task" "$WORK/task.err" || fail "a task failing: no word of --resume: $(cat "$WORK/task.err")"
    kept_task=$(simulated_points "$WORK/task/points.jsonl")
    resume_and_check "$WORK/task" "$kept_task" 1
    note3="$kept_task across rank 2 failing: $(grep -o 'rank 2 failed[^;]*' "$WORK/task.err" | head -1)"
  fi
fi

echo "mpi_resume: ok ($kept_int points kept across Ctrl-C, $kept_kill across rank 2's death, $note3)"
