#!/usr/bin/env bash
# User numbers never make an internal error (issue 25): a count, a resolution or a horizon that
# would need more memory than a machine has is refused with exit 2 naming the flag and the
# largest value that fits, or the run keeps only what its result needs (the simulator's series and
# tail: tests/simulator_memory_test.cpp). Each case answers within
# `timeout`; outside a sanitizer build they also run under a 3-GB address-space limit, where an
# unbounded allocation would end as "out of memory" (exit 1).
# Usage: hostile_counts.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/hostile_counts.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
SEED="$SRC/arms/seed-3r.yaml"
GAINS=(--kp 600,500,400 --kd 200,200,200 --beta 0.47)
SCEN=(--q0=-pi/2,0,0 --qd=pi/4,0,pi/2)
PLANE=(--x kp_scale:0.5:1.5 --y kd_scale:0.5:1.5)
if ldd "$EJTUNE" 2> /dev/null | grep libasan > /dev/null; then  # not grep -q: SIGPIPE + pipefail
  echo "note: a sanitizer build: no address-space limit (AddressSanitizer cannot run under one)"
else
  ulimit -v 3000000
fi

# run LABEL SECONDS ARGS...: exit 0 within SECONDS, one JSON object on stdout.
run() {
  local label="$1" limit="$2"
  shift 2
  timeout "$limit" "$EJTUNE" "$@" > "$WORK/stdout" 2> "$WORK/stderr"
  local rc=$?
  [[ $rc -eq 0 ]] || { fail "$label: exit $rc: $(head -3 "$WORK/stderr")"; return 1; }
  [[ "$(json_field "$WORK/stdout" 'type(j).__name__')" == dict ]] || fail "$label: stdout is not JSON"
}

# --- check: the static sequence kept every one of 10^9 iterations (12 GB in two minutes).
EXPECT_SECONDS=10 expect_bad "check --iterations 1e9" "--iterations" "at most 10000" -- \
  check "$SEED" "${GAINS[@]}" --qd=pi/4,0,pi/2 --iterations 1e9 --tol 1e-300
run "check --iterations 10000 --tol 1e-300" 20 check "$SEED" "${GAINS[@]}" --qd=pi/4,0,pi/2 --iterations 10000 \
  --tol 1e-300 --alpha 339.44 --no-global --json
expect_json "a sequence at its rounding floor stops there" '"at its fixed point to rounding" in j["static"]["stop_reason"]' True
expect_json "... after a few dozen iterations, not 10000" 'len(j["static"]["iterations"]) < 100' True

# --- region: a period of 1e9 s made every point's horizon 1e10 s; 1000 × 1000 coarse points
# made 10^6 of them (and regions built from them ran out of memory).
EXPECT_SECONDS=10 expect_bad "region --period 1e9" "--period" "at most 1000 s" -- \
  region "$SEED" "${PLANE[@]}" "${GAINS[@]}" "${SCEN[@]}" --period 1e9
EXPECT_SECONDS=10 expect_bad "region with a period axis to 1e9" "--x" "at most 1000 s" -- \
  region "$SEED" --x period:1:1e9 --y kd_scale:0.5:1.5 "${GAINS[@]}" "${SCEN[@]}"
EXPECT_SECONDS=10 expect_bad "region --resolution 1000 --coarse 1000" "--coarse" "at most 200" -- \
  region "$SEED" "${PLANE[@]}" "${GAINS[@]}" "${SCEN[@]}" --resolution 1000 --coarse 1000
points=()
for k in $(seq 1 21); do points+=(--point "1,1"); done
EXPECT_SECONDS=10 expect_bad "region with 21 --point" "--point" "at most 20" -- \
  region "$SEED" "${PLANE[@]}" "${GAINS[@]}" "${SCEN[@]}" "${points[@]}"
run "region --resolution 1000 (coarse 9) still refines" 120 region "$SEED" "${PLANE[@]}" "${GAINS[@]}" "${SCEN[@]}" \
  --alpha 339.44 --resolution 1000 --coarse 9 --no-simulation --quiet --json
expect_json "region at resolution 1000: within the point budget" 'j["cheap_points"] <= 40000' True

# --- verify: every run of plants × scenarios is kept and listed (10^6 of them: some 10 GB).
EXPECT_SECONDS=10 expect_bad "verify --plants 1000 --random 1000" "--plants" "at most 100 plants for 1000 scenarios" -- \
  verify "$SEED" "${GAINS[@]}" --random 1000 --plants 1000 --payload 0:2

finish
