#!/usr/bin/env bash
# clang-tidy's checks (.clang-tidy) on system/, the stack, warnings as errors. Needs the build's
# compile_commands.json (scripts/build.sh writes it); CI runs this after the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -f build/compile_commands.json ]] || { echo "check_tidy: no build/compile_commands.json (run scripts/build.sh)" >&2; exit 1; }
mapfile -t stack < <(git ls-files 'system/*.cpp')
clang-tidy -p build --quiet --warnings-as-errors='*' "${stack[@]}" 2> tidy.log || { cat tidy.log; rm -f tidy.log; exit 1; }
rm -f tidy.log
echo "check_tidy: clang-tidy clean on ${#stack[@]} files of system/"
