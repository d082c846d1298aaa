#!/bin/sh
# Runs every test binary in BUILD/tests and every tests/test_*.sh, and prints one summary line
# that CI can read.
build=${1:-build}
pass=0; fail=0; failed=""
for t in "$build"/tests/test_*; do
  [ -x "$t" ] || continue
  name=$(basename "$t")
  if "$t"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed $name"; fi
done
# and the shell tests of the scripts (tools/)
for t in "$(dirname "$0")"/test_*.sh; do
  [ -f "$t" ] || continue
  name=$(basename "$t")
  if sh "$t"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed $name"; fi
done
echo "TEST SUMMARY: $pass test programs passed, $fail failed${failed:+ (}${failed# }${failed:+)}"
[ "$fail" -eq 0 ]
