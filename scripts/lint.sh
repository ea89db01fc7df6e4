#!/usr/bin/env bash
# Static checks of the sources, one PASS or FAIL line each (run by the test suite, suite
# "lint"): cppcheck finds nothing in src/, tests/ and benchmarks/.
set -uo pipefail
cd "$(dirname "$0")/.."
status=0
if out=$(cppcheck --enable=warning,style,performance,portability --std=c11 --inline-suppr --quiet \
           -I include -I src/core -I src/io --suppress=missingIncludeSystem --error-exitcode=1 \
           src tests benchmarks 2>&1); then
  echo "PASS cppcheck: no findings in src/, tests/, benchmarks/"
else
  echo "FAIL cppcheck:"
  echo "$out"
  status=1
fi
exit $status
