#!/usr/bin/env bash
# scripts/stress.sh [KILLS] [MUTANTS] [FUZZ_SECONDS]: the long versions of the test suite's
# bounded reliability trials: KILLS random SIGKILLs of a small batch, each resumed and compared
# with a straight run (default 125), MUTANTS byte-flipped and truncated results files through
# info, merge, --resume and salvage (default 200), then each fuzzer for FUZZ_SECONDS (default
# 600). Prints the PASS/FAIL lines and the counts of each trial.
set -euo pipefail
cd "$(dirname "$0")/.."
kills=${1:-125} mutants=${2:-200} seconds=${3:-600}
bash scripts/build.sh build --buildtype=release -Dwerror=true
/usr/bin/python3 tests/test_reliability.py build/hydroshell --only kills,mutants --kills "$kills" --mutants "$mutants"
bash scripts/fuzz.sh "$seconds"
