#!/usr/bin/env bash
# `region` with T = 3 s and no --duration (issue 15): the default horizon leaves room for 8 updates
# before t_c plus SPEC §2's two periods after it, 8·3 + 2·3 = 30 s, so the seed's "high" gains are
# seen to converge; a horizon of 12 s (t_c ≤ 6 s: two updates) gets a warning on stderr, in the
# JSON and in the report.
# Usage: region_horizon.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/region_horizon.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
ARGS=(region "$SRC/arms/seed-3r.yaml" --x kp_scale:0.8:1.2 --y kd_scale:0.8:1.2 --kp 600,500,400 --kd 200 --beta 0.47
  --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --alpha 339.44 --resolution 3 --coarse 3 --quiet --json)

timeout 300 "$EJTUNE" "${ARGS[@]}" --out "$WORK/default" > "$WORK/stdout" 2> "$WORK/stderr" ||
  fail "region (default horizon): exit $?: $(head -3 "$WORK/stderr")"
expect_json "default horizon for T = 3 s" 'j["duration"]' 30.0
expect_json "no warning with the default horizon" '"warnings" in j' False
expect_json "the high gains converge somewhere" 'j["simulated"]["area"] > 0' True

timeout 300 "$EJTUNE" "${ARGS[@]}" --duration 12 --out "$WORK/short" > "$WORK/stdout" 2> "$WORK/stderr" ||
  fail "region --duration 12: exit $?: $(head -3 "$WORK/stderr")"
grep -qF "region: warning: the horizon of 12 s" "$WORK/stderr" || fail "no warning on stderr for a 12-s horizon"
expect_json "a 12-s horizon warns in the JSON" 'len(j["warnings"])' 1
grep -qF "Warning: the horizon of 12 s" "$WORK/short/report.md" || fail "no warning in report.md"

finish
