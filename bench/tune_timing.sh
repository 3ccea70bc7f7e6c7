#!/usr/bin/env bash
# Whole-command timing of `ejtune tune` on the seed arm (issue 5: at most 60 s on 2 cores), and
# the table of the closing note: scenario, the seed gains' convergence time, the tuned time, peak
# commanded torques and the conditions — for the seed scenario of SPEC §7 (q0 = (−π/2, 0, 0),
# q_d = (π/4, 0, π/2)). Times of both gain sets come from `ejtune verify` on that scenario; the
# tuned ones are also re-run in the SciPy reference by tests/cli/tune_*.sh.
#
# Usage: bench/tune_timing.sh [BUILD_DIR]      (default: build)
# Prints one line per case on stderr while it runs, then a Markdown table on stdout. Wall time is
# the whole process; CPU is user + system over both threads (it is the better measure on a
# machine shared with other work: on 2 idle cores wall ≈ CPU / 2 for the parallel part).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-build}"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
EJTUNE="$BUILD/ejtune"
ARM="$ROOT/arms/seed-3r.yaml"
[[ -x "$EJTUNE" ]] || { echo "tune_timing.sh: no ejtune at $EJTUNE" >&2; exit 2; }
WORK="$(mktemp -d "${TMPDIR:-/tmp}/tune_timing.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

# name | stiffness | tune flags | seed gains (kp kd beta)
CASES=(
  "medium strict|2100,4500,1500|--mode strict|200 150 0.3"
  "medium strict, torque limit 1571,439,1047|2100,4500,1500|--mode strict --torque-limit 1571,439,1047|200 150 0.3"
  "high strict|14210,29800,13500|--mode strict|600,500,400 200 0.47"
  "low relaxed|1500,1000,500|--mode relaxed|7.5,5,0.75 2000,1000,800 1/400"
  "medium strict, robust: payload 0:3, springs ±15 %|2100,4500,1500|--mode strict --payload 0:3 --stiffness-tolerance 0.15|200 150 0.3"
)

echo "| scenario | seed move: seed gains [s] | seed move: tuned [s] | speed-up | workspace, tuned: converged, median / p90 / worst [s] | workspace, seed gains | tuned peak torque on the workspace [Nm] | conditions | tune wall [s] | tune CPU [s] |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for entry in "${CASES[@]}"; do
  IFS='|' read -r name K flags seed <<< "$entry"
  read -r kp kd beta <<< "$seed"
  # shellcheck disable=SC2086
  /usr/bin/time -f "%e %U %S" -o "$WORK/time" "$EJTUNE" tune "$ARM" --stiffness "$K" $flags --quiet --json \
    > "$WORK/tune.json" 2> "$WORK/tune.err" || true
  "$EJTUNE" verify "$ARM" --stiffness "$K" --kp "$kp" --kd "$kd" --beta "$beta" --period 3 --json > "$WORK/seed.json"
  # The seed gains on tune's held-out workspace sample (100 pairs, seed 1 + 1).
  # shellcheck disable=SC2086
  "$EJTUNE" verify "$ARM" --stiffness "$K" --kp "$kp" --kd "$kd" --beta "$beta" --period 3 --random 100 --seed 2 \
    $(grep -o -- '--payload [^ ]*\|--stiffness-tolerance [^ ]*\|--torque-limit [^ ]*' <<< "$flags" | tr '\n' ' ') \
    --json > "$WORK/seed_ws.json"
  /usr/bin/python3 - "$name" "$WORK" <<'PY'
import json, sys
name, work = sys.argv[1:3]
wall, user, system = (float(x) for x in open(f"{work}/time").read().split()[-3:])
tune, seed = json.load(open(f"{work}/tune.json")), json.load(open(f"{work}/seed.json"))
t_seed = seed["per_scenario"][0]["convergence_time"]
e = tune["verification"]["per_scenario"][0]
t = e["convergence_time"]
c = tune["conditions"]
held = [x for x in tune["verification"]["per_scenario"] if x["held_out"]]
conds = "(a)–(d) hold" if c["all_hold"] else "violated: " + ",".join(k for k in "abcd" if not c["conditions"][k]["holds"])
seed_ws = json.load(open(f"{work}/seed_ws.json"))["workspace"]
def ws(w):
    f = lambda t: "∞" if t is None else f"{t:.1f}"
    return f"{w['converged']}/{w['pairs']}, {f(w['median_time'])} / {f(w['p90_time'])} / {f(w['worst_time'])}"
peaks = [max(x["peak_demanded_torque"][j] for x in held) for j in range(len(e["peak_demanded_torque"]))]
print(f"| {name} | {t_seed:.2f} | {t:.2f} | {t_seed / t:.1f}× | {ws(tune['verification']['workspace'])} | {ws(seed_ws)} "
      f"| {', '.join(str(round(x)) for x in peaks)} | {conds} | {wall:.1f} | {user + system:.1f} |")
print(f"{name}: held-out {sum(x['converged'] for x in held)}/{len(held)} converged, worst "
      f"{max((x['convergence_time'] or float('nan')) for x in held):.2f} s; gains {tune['gains']}", file=sys.stderr)
PY
done
