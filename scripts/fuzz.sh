#!/usr/bin/env bash
# libFuzzer on the arm-file loader and the expression parser (issue 15, item 7): builds
# tests/libfuzzer/ with clang (-DEJTUNE_FUZZ=ON: libFuzzer's coverage, ASan and UBSan) in
# build-fuzz/, then runs each target for FUZZ_SECONDS (default 60) from the corpus in tests/fuzz/.
# New inputs that reach new code go to build-fuzz/corpus-*/ (kept between runs); a finding is
# written as build-fuzz/crash-* (or leak-*, timeout-*) and the script fails. Not part of .ci/run:
# the seeded mutation driver (tests/fuzz_mutation_test.cpp) is the suite's bounded share.
#
# Usage: scripts/fuzz.sh [arm_file_fuzzer|expression_fuzzer ...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-fuzz"
seconds="${FUZZ_SECONDS:-60}"
log="$build/fuzz-build.log"
mkdir -p "$build"
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(arm_file_fuzzer urdf_fuzzer expression_fuzzer rest_log_fuzzer)

CXX="${CXX:-clang++}" cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEJTUNE_FUZZ=ON \
  -DEJTUNE_BUILD_TESTS=OFF -DEJTUNE_BUILD_BENCH=OFF -DEJTUNE_PYTHON=OFF -DEJTUNE_MPI=OFF > "$log" 2>&1 ||
  { cat "$log"; exit 1; }
# The URDF target loads the urdfdom plug-in, built here with the same sanitizers.
cmake --build "$build" -j"${JOBS:-2}" --target "${targets[@]}" ejtune_urdfdom >> "$log" 2>&1 || { tail -n 40 "$log"; exit 1; }

export EJTUNE_PLUGIN_DIR="$build"
export UBSAN_OPTIONS="suppressions=$root/tests/sanitize/ubsan.supp:print_stacktrace=1:halt_on_error=1"
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus-$t"
  mkdir -p "$corpus"
  case "$t" in
    arm_file_fuzzer)
      seeds=("$root/tests/fuzz/arms")
      dict="$root/tests/fuzz/arm_file.dict" ;;
    urdf_fuzzer)
      # A directory of seeds (a file given to libFuzzer is run once, not fuzzed): the URDFs of
      # tests/fuzz/urdf/ (the seed arm, and past findings replayed on every run) and the iiwa.
      seeds=("$build/seeds-urdf")
      mkdir -p "${seeds[0]}"
      cp "$root"/tests/fuzz/urdf/*.urdf "$root/arms/lbr_iiwa7.urdf" "${seeds[0]}/"
      dict="$root/tests/fuzz/urdf.dict" ;;
    expression_fuzzer)
      # One seed file per line of expressions.txt.
      seeds=("$build/seeds-expressions")
      mkdir -p "${seeds[0]}"
      n=0
      while IFS= read -r line; do
        [[ -n "$line" ]] && printf '%s' "$line" > "${seeds[0]}/line-$((n += 1))"
      done < "$root/tests/fuzz/expressions.txt"
      dict="$root/tests/fuzz/expression.dict" ;;
    rest_log_fuzzer)
      seeds=("$root/tests/fuzz/rest_logs")
      dict="$root/tests/fuzz/rest_log.dict" ;;
    *) echo "fuzz: unknown target $t" >&2; exit 2 ;;
  esac
  echo "fuzz: $t for $seconds s (corpus $corpus)" >&2
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: memory past 2 GB is a finding.
  (cd "$build" && "./tests/libfuzzer/$t" "$corpus" "${seeds[@]}" -dict="$dict" -max_total_time="$seconds" -timeout=10 \
     -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1) || status=1
done
exit $status
