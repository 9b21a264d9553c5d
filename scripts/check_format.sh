#!/usr/bin/env bash
# Style checks CI runs before the tests:
#   clang-format (.clang-format) on every C++ file of the tree: nothing to change;
#   clang-tidy (.clang-tidy) on system/, the stack, when SYLVA_TIDY=1 (needs build/compile_commands.json).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if ! clang-format --dry-run -Werror "${files[@]}" 2> format.log; then
  grep -m 20 'error:' format.log || true
  echo "check_format: $(grep -c 'error:' format.log) places need clang-format (clang-format -i FILE)" >&2
  rm -f format.log
  exit 1
fi
rm -f format.log
echo "check_format: ${#files[@]} files formatted"
if [[ "${SYLVA_TIDY:-0}" == 1 ]]; then
  mapfile -t stack < <(git ls-files 'system/*.cpp')
  clang-tidy -p build --quiet --warnings-as-errors='*' "${stack[@]}" 2>/dev/null
  echo "check_format: clang-tidy clean on ${#stack[@]} files of system/"
fi
