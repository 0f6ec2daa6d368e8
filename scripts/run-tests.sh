#!/usr/bin/env bash
# Installs, builds and runs the whole test suite (what CI runs).
#   --sanitize   the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer into
#                build-sanitize/ (several times slower: tests get 3600 s each); any report
#                fails its test.
set -euo pipefail
cd "$(dirname "$0")/.."
case ${1:-} in
  "")
    bash scripts/build.sh
    timeout=900
    cd build ;;
  --sanitize)
    bash scripts/install-deps.sh
    cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRJ_SANITIZE=ON
    cmake --build build-sanitize -j"$(nproc)"
    timeout=3600
    cd build-sanitize
    # Leaks are reported too; a UBSan finding aborts (-fno-sanitize-recover) with its stack.
    export ASAN_OPTIONS=abort_on_error=1:detect_stack_use_after_return=1
    export UBSAN_OPTIONS=print_stacktrace=1 ;;
  *)
    echo "run-tests.sh: unknown option $1 (only --sanitize)" >&2
    exit 2 ;;
esac
ctest --output-on-failure -j"$(nproc)" --timeout "$timeout"
