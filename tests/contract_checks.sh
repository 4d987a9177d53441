# What the command-line contract scripts share (sourced, not run): a scratch folder removed on
# exit, check DESCRIPTION COMMAND... (the command must succeed; counted when it does not),
# one_line FILE, and finish WHAT, which reports the count and sets the exit status.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
one_line() { [ "$(wc -l < "$1")" -eq 1 ]; }
finish() {
  if [ $failures -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "all $1 checks passed"
}
