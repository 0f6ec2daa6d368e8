#!/usr/bin/env bash
# Fuzzes the readers of outside input with libFuzzer (Debian's clang, with ASan and UBSan):
# builds the harnesses of tests/fuzz into build-fuzz/, runs each for SECONDS, and merges the
# inputs that found new coverage into tests/fuzz/corpus/NAME/ (which CI replays). A crash
# leaves its input as build-fuzz/crash-NAME/crash-* and makes the script fail.
# Usage: scripts/fuzz.sh [SECONDS] [NAME...]   (default 60 s each; names: quantity material
#        curve mesh vtp)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift $(($# > 0 ? 1 : 0))
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(quantity material curve mesh vtp)
bash scripts/install-deps.sh clang libclang-rt-14-dev libomp-14-dev
mkdir -p build-fuzz
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRJ_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ > build-fuzz/build.log
cmake --build build-fuzz -j"$(nproc)" --target "${names[@]/#/fuzz_}" >> build-fuzz/build.log
status=0
for name in "${names[@]}"; do
  corpus=tests/fuzz/corpus/$name work=build-fuzz/corpus-$name crashes=build-fuzz/crash-$name
  mkdir -p "$work" "$crashes"
  # ASan's leak check is off: the readers keep no state, and the tools' exits are not in scope.
  ASAN_OPTIONS=detect_leaks=0 OMP_NUM_THREADS=1 build-fuzz/bin/fuzz_$name "$work" "$corpus" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$crashes/" \
    -print_final_stats=1 2> "build-fuzz/fuzz-$name.log" || status=1
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz-$name.log" |
    sed "s/^/$name: /"
  ASAN_OPTIONS=detect_leaks=0 build-fuzz/bin/fuzz_$name -merge=1 -artifact_prefix="$crashes/" \
    "$corpus" "$work" \
    2> "build-fuzz/merge-$name.log" || status=1
  echo "$name: corpus $(ls "$corpus" | wc -l) inputs; crashes $(ls "$crashes" | wc -l)"
done
exit $status
