# Sourced by the tests of scripts/get_datasets.sh: a scratch folder removed on
# exit ($work), the pass/fail tally, and running the script under test
# ($script, set by the caller before `run`).

work=$(mktemp -d)
trap 'chmod -R u+w "$work" 2> /dev/null; rm -rf "$work"' EXIT

passed=0
failed=0
check() {  # check DESCRIPTION COMMAND...: one passed or failed check
  local what=$1; shift
  if "$@"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $what" >&2
  fi
}
run() {  # run ARGS...: the script's status, stdout and stderr in $status, $out, $err
  status=0
  bash "$script" "$@" > "$work/out" 2> "$work/err" || status=$?
  out=$(cat "$work/out")
  err=$(cat "$work/err")
}
has_line() { grep -qxF -- "$2" <<< "$1"; }
one_line() { [ -n "$1" ] && [ "$(wc -l <<< "$1")" -eq 1 ]; }
# finish NAME: the tally, and the test's status.
finish() {
  echo "$1: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
