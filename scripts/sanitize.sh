#!/usr/bin/env bash
# The suite under AddressSanitizer + UndefinedBehaviorSanitizer (issue 15): configures
# build-sanitize/ with -DEJTUNE_SANITIZE=ON, builds, and runs ctest there with the UBSan
# suppression file for CGAL's arrangement downcasts (tests/sanitize/ubsan.supp says why).
# Not part of .ci/run: on two cores the build takes about 30 minutes and the suite about an hour.
#
# Usage: scripts/sanitize.sh [CTEST ARGS...]
#   scripts/sanitize.sh                          # everything
#   EJTUNE_SANITIZE_TARGETS="ejtune expression_test fuzz_mutation_test" \
#     scripts/sanitize.sh -R 'Expression|FuzzMutation|cli.hostile'   # a subset, minutes
# JOBS=N sets the parallelism (default 2). Any report ends the test that caused it (halt_on_error).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-sanitize"
jobs="${JOBS:-2}"

# -O1 -g1: line tables are all the reports' stack traces need, and they compile faster than -O2 -g.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEJTUNE_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
if [[ -n "${EJTUNE_SANITIZE_TARGETS:-}" ]]; then
  # shellcheck disable=SC2086  # a list of target names
  cmake --build "$build" -j"$jobs" --target $EJTUNE_SANITIZE_TARGETS
else
  cmake --build "$build" -j"$jobs"
fi

export UBSAN_OPTIONS="suppressions=$root/tests/sanitize/ubsan.supp:print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
echo "sanitize: UBSAN_OPTIONS=$UBSAN_OPTIONS" >&2
echo "sanitize: ASAN_OPTIONS=$ASAN_OPTIONS" >&2
ctest --test-dir "$build" -j"$jobs" --timeout 3600 --output-on-failure "$@"
