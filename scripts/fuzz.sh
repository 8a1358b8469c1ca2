#!/usr/bin/env bash
# Runs each fuzz target of a clang build (ECHELON_FUZZ=ON; setup.sh test makes build-san/)
# for a bounded time from the committed seeds. A finding is saved as
# OUT/<target>/crash-*; add it to tests/fuzz/regressions/<target>/ once fixed (the normal
# build's ctest replays every file there).
#   scripts/fuzz.sh BUILD_DIR SECONDS_PER_TARGET [OUT] [TARGET ...]
# ECHELON_FUZZ_SEED fixes libFuzzer's seed (CI: 1, so that a run explores the same way each
# time; unset, each run explores anew).
set -uo pipefail
cd "$(dirname "$0")/.."
build=$1 seconds=$2 out=${3:-$build/fuzz-findings}
shift $(( $# < 3 ? $# : 3 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario fll torque_csv request samples mcap)
declare -A seeds=(
  [scenario]="scenarios tests/data"
  [fll]="config/rules tests/data"
  [torque_csv]="tests/fuzz/corpus/torque_csv tests/data"
  [request]="tests/fuzz/corpus/request"
  [samples]="tests/fuzz/corpus/samples"
  [mcap]="tests/fuzz/corpus/mcap"
)
# Fast DDS 2.9.1 trips ASan's new/delete size check (docs/testing.md); the loaders' yaml-cpp
# and the generated types leak nothing we look for here.
export ASAN_OPTIONS=${ASAN_OPTIONS:-new_delete_type_mismatch=0:detect_leaks=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
for t in "${targets[@]}"; do
  mkdir -p "$out/$t/corpus"
  # A target with no regression yet has no folder for them (git keeps no empty folders).
  dirs="${seeds[$t]}"
  [ -d "tests/fuzz/regressions/$t" ] && dirs="$dirs tests/fuzz/regressions/$t"
  # shellcheck disable=SC2086
  if "$build/tests/fuzz/fuzz_$t" "$out/$t/corpus" $dirs \
      -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=1024 -timeout=10 \
      ${ECHELON_FUZZ_SEED:+-seed=$ECHELON_FUZZ_SEED} \
      -artifact_prefix="$out/$t/" -print_final_stats=1 > "$out/$t/log.txt" 2>&1; then
    echo "fuzz_$t: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$out/$t/log.txt" | grep -o '[0-9]*$') inputs in ${seconds} s, no finding"
  else
    failed=1
    echo "fuzz_$t: FINDING (log: $out/$t/log.txt)"
    grep -E "ERROR|SUMMARY|fuzz property|terminate|what\(\)" "$out/$t/log.txt" | head -8
    ls "$out/$t"/crash-* "$out/$t"/leak-* "$out/$t"/timeout-* "$out/$t"/oom-* 2>/dev/null | head -3
  fi
done
exit $failed
