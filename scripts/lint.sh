#!/usr/bin/env bash
# Static checks of the sources, one PASS or FAIL line each (run by the test suite, suite
# "lint"): cppcheck finds nothing in src/, tests/ and benchmarks/, every C source is laid
# out as .clang-format says (apply it with `clang-format -i FILE`), and src/ has no include
# circle and no upward include (scripts/include_graph.py).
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
unformatted=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done < <(git ls-files '*.c' '*.h' 2>/dev/null || find src include tests benchmarks -name '*.[ch]')
if [ ${#unformatted[@]} -eq 0 ]; then
  echo "PASS clang-format: every C source as .clang-format lays it out"
else
  echo "FAIL clang-format: ${#unformatted[@]} files differ from .clang-format (clang-format -i FILE): ${unformatted[*]}"
  status=1
fi
if out=$(/usr/bin/python3 scripts/include_graph.py --quiet 2>&1); then
  echo "PASS include graph: no circle, no upward include ($(echo "$out" | tail -n 1))"
else
  echo "FAIL include graph (scripts/include_graph.py):"
  echo "$out"
  status=1
fi
exit $status
