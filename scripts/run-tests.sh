#!/usr/bin/env bash
# Installs, builds and runs the whole test suite (what CI runs).
#   --sanitize   the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer into
#                build-sanitize/ (about 12 times slower: tests get 3600 s each); any report
#                fails its test.
# Further arguments go to ctest: --sanitize -R Restart runs those tests, -E DirectShear all
# the others.
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=false
if [ "${1:-}" = --sanitize ]; then
  sanitize=true
  shift
fi
if ! $sanitize; then
  bash scripts/build.sh
  timeout=900
  cd build
else
  bash scripts/install-deps.sh
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRJ_SANITIZE=ON
  cmake --build build-sanitize -j"$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"
  timeout=3600
  cd build-sanitize
  # Leaks are reported too; a UBSan finding aborts (-fno-sanitize-recover) with its stack.
  # Stack use after return is not checked: its fake frames double the time of a run (the
  # genesis of rj-bench --particles 3000: 57 s without, 104 s with, 4.7 s unsanitized).
  export ASAN_OPTIONS=abort_on_error=1:detect_stack_use_after_return=0
  export UBSAN_OPTIONS=print_stacktrace=1
  # OSMesa keeps the framebuffers it allocates; nothing of ours is suppressed.
  export LSAN_OPTIONS=suppressions=$PWD/../tests/sanitizer/lsan.supp
fi
# (GNU nproc reports OMP_NUM_THREADS when it is set: the cores are counted without it, so an
# OMP_NUM_THREADS=1 in the caller's environment does not make the suite serial.)
ctest --output-on-failure -j"$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)" --timeout "$timeout" "$@"
