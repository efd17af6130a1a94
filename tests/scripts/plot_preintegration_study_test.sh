#!/usr/bin/env bash
# Tests scripts/plot_preintegration_study.py on a small run of
# `lieslam preintegration-study` (binary given as $1, default build/lieslam):
# both figures are written, an overlay run is accepted, and a folder without
# the CSVs is refused with a one-line message and a nonzero status.
#
#   bash tests/scripts/plot_preintegration_study_test.sh [LIESLAM]
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
lieslam=${1:-$root/build/lieslam}
script=$root/scripts/plot_preintegration_study.py
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "SKIP: no matplotlib"
  exit 0
fi
if [ ! -x "$lieslam" ]; then
  echo "SKIP: no lieslam binary at $lieslam"
  exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$lieslam" preintegration-study --sweep=all --trials=4 --out="$work/run" >/dev/null ||
  fail "the study did not run"
"$lieslam" preintegration-study --sweep=interval --density_scale=10 --trials=4 \
  --out="$work/other" >/dev/null || fail "the second study did not run"
/usr/bin/python3 "$script" "$work/run" "$work/other" "x10" || fail "the script failed"
for f in noise_nees.png interval_nees.png; do
  [ -s "$work/run/$f" ] || fail "no $f"
done
ls "$work/run" | grep -q '\.tmp\.' && fail "a temporary file was left"

mkdir -p "$work/empty"
message=$(/usr/bin/python3 "$script" "$work/empty" 2>&1)
status=$?
[ "$status" -ne 0 ] || fail "an empty folder was accepted"
[ "$(printf '%s\n' "$message" | wc -l)" -eq 1 ] || fail "not one line: $message"
/usr/bin/python3 "$script" >/dev/null 2>&1 && fail "no arguments were accepted"

if [ "$failures" -eq 0 ]; then echo "PASS"; else exit 1; fi
