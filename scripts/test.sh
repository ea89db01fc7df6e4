#!/usr/bin/env bash
# The test suite: set up, build in four configurations and test each. Ends with
# "N passed, N failed", counting every PASS/FAIL check of every test program (a program that
# fails without printing FAIL, e.g. a sanitizer report or a crash, counts as one failure).
#   build/           release, gcc: every suite (unit, cli, integration, mpi, bench, lint)
#   build-sanitize/  debug, AddressSanitizer + UndefinedBehaviorSanitizer: unit, cli
#   build-nompi/     release without MPI (the serial fallback of the MPI layer): unit, cli
#   build-clang/     release, clang: unit
#   build-fuzz/      clang with libFuzzer, ASan and UBSan: the config and results-file fuzzers,
#                    45 s each on their corpora (scripts/fuzz.sh SECONDS for longer)
# Warnings are errors in all five.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit 1
bash scripts/build.sh build --buildtype=release -Dwerror=true || exit 1
bash scripts/build.sh build-sanitize --buildtype=debug -Dwerror=true \
  -Db_sanitize=address,undefined -Db_lundef=false \
  -Dc_args=-fno-sanitize-recover=all -Dc_link_args=-fno-sanitize-recover=all || exit 1
bash scripts/build.sh build-nompi --buildtype=release -Dwerror=true -Dmpi=disabled || exit 1
CC=clang bash scripts/build.sh build-clang --buildtype=release -Dwerror=true || exit 1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
meson test -C build --print-errorlogs >build.test.log 2>&1 || status=1
meson test -C build-sanitize --suite unit --suite cli --print-errorlogs >build-sanitize.test.log 2>&1 || status=1
meson test -C build-nompi --suite unit --suite cli --print-errorlogs >build-nompi.test.log 2>&1 || status=1
meson test -C build-clang --suite unit --print-errorlogs >build-clang.test.log 2>&1 || status=1
bash scripts/fuzz.sh 45 >build-fuzz.test.log 2>&1 || status=1
python3 scripts/summarize.py build/meson-logs/testlog.json build-sanitize/meson-logs/testlog.json \
  build-nompi/meson-logs/testlog.json build-clang/meson-logs/testlog.json build-fuzz/meson-logs/testlog.json || status=1
exit $status
