#!/usr/bin/env bash
# Speed and agreement of `ejtune simulate` against the independent SciPy reference
# (bench/reference/elastic_arm.py) on the seed "high" scenario (SPEC 7):
#   seed arm, K from the file (14210, 29800, 13500), K_P 600,500,400, K_D 200 x3, beta 0.47,
#   q0 (-pi/2, 0, 0) at rest, q_d (pi/4, 0, pi/2), timer T = 3 s, 12 s horizon.
# Both run as whole processes (start-up included), several repetitions each.
#
# Usage: bench/compare_scipy.sh [BUILD_DIR]        (default: build)
# Environment: RUNS per round (default 10), ROUNDS (default 3), WARMUP (default 1),
#              ARM (default arms/seed-3r.yaml),
#              PYTHON (default /usr/bin/python3: Debian's, which has NumPy/SciPy/PyYAML).
#              NO_HYPERFINE=1 forces the plain bash timing loop.
# Prints both mean wall times, the ratio scipy/ejtune and the largest relative difference of
# the per-update `error` values of the two JSON outputs.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-build}"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
EJTUNE="$BUILD/ejtune"
ARM="${ARM:-$ROOT/arms/seed-3r.yaml}"
PYTHON="${PYTHON:-/usr/bin/python3}"
REFERENCE="$ROOT/bench/reference/elastic_arm.py"
RUNS="${RUNS:-10}"
ROUNDS="${ROUNDS:-3}"
WARMUP="${WARMUP:-1}"

die() { echo "compare_scipy.sh: $*" >&2; exit 2; }
[[ -x "$EJTUNE" ]] || die "no ejtune executable at $EJTUNE (build first, or pass the build dir)"
[[ -f "$ARM" ]] || die "no arm file at $ARM"
[[ -f "$REFERENCE" ]] || die "no reference at $REFERENCE"
"$PYTHON" -c 'import numpy, scipy, yaml' 2>/dev/null \
  || die "$PYTHON lacks numpy/scipy/yaml (apt-get install python3-numpy python3-scipy python3-yaml)"

# shellcheck disable=SC2054  # the commas separate vector entries inside one argument
SCENARIO=(--kp 600,500,400 --kd 200,200,200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2)
EJ_CMD=("$EJTUNE" simulate "$ARM" "${SCENARIO[@]}" --trigger timer --period 3 --duration 12 --json)
PY_CMD=("$PYTHON" "$REFERENCE" "$ARM" "${SCENARIO[@]}" --period 3 --duration 12)

WORK="$(mktemp -d "${TMPDIR:-/tmp}/compare_scipy.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

# One run each for the outputs (also checks both succeed before timing anything).
"${EJ_CMD[@]}" > "$WORK/ejtune.json" || die "ejtune simulate failed (exit $?)"
"${PY_CMD[@]}" > "$WORK/scipy.json" || die "reference failed (exit $?)"

quote() { local out="" a; for a in "$@"; do out+="$(printf '%q' "$a") "; done; echo "${out% }"; }

if [[ -z "${NO_HYPERFINE:-}" ]] && command -v hyperfine > /dev/null; then
  # -N: each command is exec'd directly (no shell whose start-up hyperfine would have to
  # subtract); their output goes to /dev/null. ROUNDS alternate the two, so that both see the
  # same states of a shared or virtual machine (whole batches shift by several ms there); the
  # headline is the ratio of the medians over all runs, which single hits do not move.
  for ((round = 1; round <= ROUNDS; round++)); do
    hyperfine -N --output=null --style basic --warmup "$WARMUP" --runs "$RUNS" \
      --export-json "$WORK/timing-$round.json" \
      -n ejtune "$(quote "${EJ_CMD[@]}")" \
      -n scipy "$(quote "${PY_CMD[@]}")" >&2
  done
  read -r T_EJ T_PY M_EJ M_PY ROUND_RATIOS < <("$PYTHON" - "$WORK"/timing-*.json <<'EOF'
import json, statistics, sys
times = {"ejtune": [], "scipy": []}
ratios = []
for path in sys.argv[1:]:
    r = {x["command"]: x for x in json.load(open(path))["results"]}
    for k in times: times[k] += r[k]["times"]
    ratios.append("%.0f" % (r["scipy"]["median"] / r["ejtune"]["median"]))
print(statistics.mean(times["ejtune"]), statistics.mean(times["scipy"]),
      statistics.median(times["ejtune"]), statistics.median(times["scipy"]), ",".join(ratios))
EOF
)
  TIMER=hyperfine
else
  mean_seconds() {   # mean wall time of RUNS runs of "$@" after WARMUP runs, in seconds
    local i start end total=0
    for ((i = 0; i < WARMUP; i++)); do "$@" > /dev/null; done
    for ((i = 0; i < RUNS; i++)); do
      start=$(date +%s%N); "$@" > /dev/null; end=$(date +%s%N)
      total=$((total + end - start))
    done
    "$PYTHON" -c "print($total / 1e9 / $RUNS)"
  }
  T_EJ=$(mean_seconds "${EJ_CMD[@]}")
  T_PY=$(mean_seconds "${PY_CMD[@]}")
  M_EJ=$T_EJ M_PY=$T_PY ROUNDS=1 ROUND_RATIOS=-  # the plain loop keeps no per-run times
  TIMER="bash loop"
fi

"$PYTHON" - "$WORK/ejtune.json" "$WORK/scipy.json" "$T_EJ" "$T_PY" "$M_EJ" "$M_PY" "$RUNS" "$TIMER" \
  "$ROUNDS" "$ROUND_RATIOS" <<'EOF'
import json, sys
ej, py = (json.load(open(p)) for p in sys.argv[1:3])
t_ej, t_py, m_ej, m_py = (float(x) for x in sys.argv[3:7])
runs, timer, rounds, round_ratios = sys.argv[7:11]
print("scenario: seed high (T = 3 s, 12 s), %s rounds of %s runs each, timed with %s" % (rounds, runs, timer))
print("ratio of medians per round:               %s" % round_ratios)
print("ejtune simulate wall time, median / mean: %.4f s / %.4f s" % (m_ej, t_ej))
print("scipy reference wall time, median / mean: %.4f s / %.4f s" % (m_py, t_py))
print("ratio scipy/ejtune, medians:              %.1f" % (m_py / m_ej))
print("ratio scipy/ejtune, means:                %.1f" % (t_py / t_ej))
e_ej = [u["error"] for u in ej["updates"]]
e_py = [u["error"] for u in py["updates"]]
print("per-update error ejtune: %s" % ", ".join("%.6g" % e for e in e_ej))
print("per-update error scipy:  %s" % ", ".join("%.6g" % e for e in e_py))
if len(e_ej) != len(e_py):
    print("update counts differ: ejtune %d, scipy %d" % (len(e_ej), len(e_py)))
    sys.exit(1)
rel = max((abs(a - b) / abs(b) for a, b in zip(e_ej, e_py)), default=0.0)
print("max relative difference of per-update error: %.3e" % rel)
EOF
