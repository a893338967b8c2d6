#!/usr/bin/env bash
# The function-length checker on a made-up tree: a 120-line function passes, a 121-line one
# (a free function, a method, a lambda at file scope) is named with its file, line and length, exit 1.
# Usage: check_function_length_test.sh PYTHON SOURCE_DIR
set -euo pipefail
PY=$1
CHECK=$2/scripts/check-function-length.py
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

body() {  # body N: a function body of N lines in all, braces included
  echo "{"
  for ((i = 0; i < $1 - 2; i++)); do echo "  x += $i;"; done
  echo "}"
}
mkdir -p "$T/formfinding/base" "$T/gui"
{ echo "int ok(int x)"; body 119; } > "$T/formfinding/base/ok.cpp"   # signature line + 119 = 120
"$PY" "$CHECK" "$T" > "$T/out.txt" || { cat "$T/out.txt"; echo "FAIL: 120 lines rejected"; exit 1; }
grep -q "none over 120 lines" "$T/out.txt" || { cat "$T/out.txt"; echo "FAIL: summary"; exit 1; }

{ echo "int tooLong(int x)"; body 120; } > "$T/formfinding/base/long.cpp"
{ echo "struct S { int m(int x)"; body 120; echo "};"; } > "$T/gui/method.h"
{ echo "auto f = [](int x)"; body 121; echo ";"; } > "$T/gui/lambda.cpp"  # a lambda starts at its brace
rc=0
"$PY" "$CHECK" "$T" > "$T/out.txt" || rc=$?
cat "$T/out.txt"
[ "$rc" = 1 ] || { echo "FAIL: exit $rc, expected 1"; exit 1; }
grep -q "formfinding/base/long.cpp:1: tooLong is 121 lines (limit 120)" "$T/out.txt" || { echo "FAIL: free function"; exit 1; }
grep -q "gui/method.h:1: S::m is 121 lines" "$T/out.txt" || { echo "FAIL: method"; exit 1; }
grep -q "gui/lambda.cpp:2: lambda is 121 lines" "$T/out.txt" || { echo "FAIL: lambda"; exit 1; }
if grep -q "ok.cpp" "$T/out.txt"; then echo "FAIL: the 120-line function is listed"; exit 1; fi
"$PY" "$CHECK" "$T" --limit 130 > /dev/null || { echo "FAIL: --limit"; exit 1; }
echo "ok"
