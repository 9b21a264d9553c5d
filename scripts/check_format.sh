#!/usr/bin/env bash
# CI's style check before the tests: clang-format (.clang-format) on every tracked C++ file has
# nothing to change. (scripts/check_tidy.sh, after the build, runs clang-tidy on the stack.)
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
