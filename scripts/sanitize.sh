#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (with float-cast-
# overflow, which GCC's `undefined` leaves out), every report fatal, in build-asan/; then the
# bounded fuzz pass over every file reader (tests/fuzz_readers.cc). Run by .ci/run.
# Usage: scripts/sanitize.sh [ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# Not here: the Python module (an instrumented library cannot load into Debian's uninstrumented
# python3), the install test (its external projects link the instrumented libraries without
# the sanitizers), the README's commands (they use the Python module and the install) and
# fused_nees (a statistical guard over 95 runs: its code, the Monte Carlo, merge and the fused
# prior, runs here in the other tests); all run in build/.
# -O1 -g1 (line tables only): the instrumented build compiles in about half the time of
# RelWithDebInfo (-O2 -g), and the reports still name file and line.
# The test sources themselves at -O0 (SPMTWIN_TEST_CXX_FLAGS): what they test runs in the
# libraries, at -O1; they compile in about 60 % of the time.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=None -DSPMTWIN_BUILD_BENCH=OFF -DSPMTWIN_BUILD_PYTHON=OFF \
  -DSPMTWIN_TEST_CXX_FLAGS=-O0 \
  -DCMAKE_CXX_FLAGS="$flags -O1 -g1" -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" \
  -DCMAKE_MODULE_LINKER_FLAGS="$flags" >/dev/null
cmake --build build-asan --parallel "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" --exclude-regex '^(install_tree|readme_commands|fused_nees)$' "$@"
