#!/usr/bin/env bash
# CTest's runner of the examples: passes only if the example exits with 0 and prints a line
# matching PATTERN (extended regular expression). Prints what the example printed.
#   expect_output.sh PATTERN PROGRAM [ARGS...]
set -uo pipefail
pattern=$1
shift
output=$("$@")
code=$?
printf '%s\n' "$output"
if [[ $code -ne 0 ]]; then echo "expect_output: $1 exited with $code" >&2; exit 1; fi
if ! grep -Eq -- "$pattern" <<<"$output"; then echo "expect_output: no line matches '$pattern'" >&2; exit 1; fi
