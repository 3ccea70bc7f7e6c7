#!/usr/bin/env bash
# The region report's "done when" (issue 6), measured end to end as a user runs it:
#   seed arm, medium stiffness base K_0 = (2100, 4500, 1500), K_P,0 = 200, K_D = 150, β = 0.3,
#   q_0 = (−π/2, 0, 0) → q_d = (π/4, 0, π/2), timer T = 3 s, 30-s horizon (SPEC §7 "medium"),
#   plane stiffness_scale 0.2–4 × kp_scale 0.5–4, boundaries resolved as a 40×40 grid, 2 threads.
# Checks: wall time ≤ 180 s; simulations ≤ 40 % of the full grid's 1600; the theory region's area
# within 3 % of its closed form (4 − s*)(4 − k*), s* = 2α/((1 − 2β) λ_min(K_0)), k* = α/λ_min(K_P,0)
# with the α the run used; and `reproduce` with all its figures in under 60 s.
# With FULL=1 it also runs the full 40×40 grid (--coarse 40) and compares the simulated areas.
#
# Usage: bench/region_timing.sh [BUILD_DIR]      (default: build)
# Environment: ALPHA (pass --alpha; default: ejtune computes α), FULL=1, OUT (default: a temp dir).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-build}"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
EJTUNE="$BUILD/ejtune"
PY=/usr/bin/python3
[[ -x "$EJTUNE" ]] || { echo "region_timing.sh: no ejtune at $EJTUNE (build first)" >&2; exit 2; }
OUT="${OUT:-$(mktemp -d "${TMPDIR:-/tmp}/region_timing.XXXXXX")}"
mkdir -p "$OUT"
ALPHA_FLAG=()
[[ -n "${ALPHA:-}" ]] && ALPHA_FLAG=(--alpha "$ALPHA")
ARGS=("$ROOT/arms/seed-3r.yaml" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 --period 3
      --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 30 --x stiffness_scale:0.2:4 --y kp_scale:0.5:4
      --resolution 40 --threads 2 --quiet "${ALPHA_FLAG[@]}")

seconds() { date +%s.%N; }
t0=$(seconds)
"$EJTUNE" region "${ARGS[@]}" --out "$OUT/region" --json > "$OUT/region.json.out"
t1=$(seconds)
region_wall=$("$PY" -c "print($t1 - $t0)")

if [[ "${FULL:-0}" == 1 ]]; then
  "$EJTUNE" region "${ARGS[@]}" --coarse 40 --no-simulation --json > /dev/null  # warm caches
  "$EJTUNE" region "${ARGS[@]}" --coarse 40 --json > "$OUT/full.json.out"
fi

t2=$(seconds)
"$EJTUNE" reproduce --out "$OUT/reproduce" --threads 2 --json > "$OUT/reproduce.json.out"
t3=$(seconds)
reproduce_wall=$("$PY" -c "print($t3 - $t2)")

"$PY" - "$OUT" "$region_wall" "$reproduce_wall" "${FULL:-0}" <<'PYEOF'
import json, os, sys
out, region_wall, reproduce_wall, full = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4] == "1"
r = json.load(open(os.path.join(out, "region.json.out")))
alpha, beta = r["alpha"]["value"], 0.3
s_star, k_star = 2 * alpha / ((1 - 2 * beta) * 1500.0), alpha / 200.0
exact = (4 - s_star) * (4 - k_star)
sims = r["simulations"]
ok = True
def check(cond, text):
    global ok
    print(("ok   " if cond else "FAIL ") + text)
    ok = ok and cond
print(f"alpha = {alpha} ({r['alpha']['source']})")
print(f"areas (plane {r['domain_area']:.4g}): theory {r['theory']['area']:.4f}, static {r['static']['area']:.4f}, "
      f"simulated {r['simulated']['area']:.4f}")
print(f"overlaps: theory∩simulated {r['overlap']['theory_simulated']:.4f}, static∩simulated "
      f"{r['overlap']['static_simulated']:.4f}, theory∩static {r['overlap']['theory_static']:.4f}")
print(f"the conditions cover {r['overlap']['conditions_cover_percent']:.1f} % of what converges; "
      f"{r['overlap']['theory_converges_percent']:.1f} % of where they hold converges; the static map contracts on "
      f"{r['overlap']['static_covers_percent']:.1f} % of what converges")
print(f"sampling: {sims['used']} simulations of a {sims['full_grid']}-point grid "
      f"({100 * sims['fraction_of_full_grid']:.1f} %), {r['cheap_points']} points for the conditions, "
      f"{r['unresolved_edges']} unresolved boundary edges, simulation CPU time {sims['seconds']:.1f} s")
check(abs(r["theory"]["area"] - exact) <= 0.03 * exact,
      f"theory area {r['theory']['area']:.4f} vs closed form {exact:.4f} ({100 * (r['theory']['area'] / exact - 1):+.2f} %)")
check(sims["used"] <= 0.4 * sims["full_grid"], f"simulations {sims['used']} <= 40 % of {sims['full_grid']}")
check(region_wall <= 180.0, f"region wall time {region_wall:.1f} s <= 180 s (2 threads)")
if full:
    f = json.load(open(os.path.join(out, "full.json.out")))
    print(f"full grid: simulated area {f['simulated']['area']:.4f} from {f['simulations']['used']} simulations; "
          f"adaptive {r['simulated']['area']:.4f} ({100 * (r['simulated']['area'] / f['simulated']['area'] - 1):+.2f} %)")
rep = json.load(open(os.path.join(out, "reproduce.json.out")))
check(rep["figures"]["rendered"] == 30, f"reproduce rendered {rep['figures']['rendered']} of 30 figures")
check(reproduce_wall <= 60.0, f"reproduce wall time {reproduce_wall:.1f} s <= 60 s")
print(f"outputs in {out}")
sys.exit(0 if ok else 1)
PYEOF
