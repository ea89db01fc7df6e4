#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: builds build-fuzz/ (clang, libFuzzer, AddressSanitizer and UBSan)
# and runs the config fuzzer and the results-file fuzzer for SECONDS each (default 600), on
# corpora kept in build-fuzz/ between runs. The test suite (scripts/test.sh) runs the same for
# a bounded time (45 s each). Crashing inputs: build-fuzz/fuzz-artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
CC=clang bash scripts/build.sh build-fuzz --buildtype=debugoptimized -Dwerror=true -Dfuzz=true \
  -Db_sanitize=address,undefined -Db_lundef=false \
  -Dc_args='-fsanitize=fuzzer-no-link -fno-sanitize-recover=all' \
  -Dc_link_args='-fsanitize=fuzzer-no-link -fno-sanitize-recover=all'
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export HS_FUZZ_SECONDS=$seconds
meson test -C build-fuzz --suite fuzz --print-errorlogs
grep -h -E '^(PASS|FAIL)' build-fuzz/meson-logs/testlog.txt
