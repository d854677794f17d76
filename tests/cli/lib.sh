# lib.sh — what the command-line tests share; sourced, not run.
#   work      a scratch folder, removed on exit
#   fail MSG  counts a failure;  expect CODE CMD...  runs CMD (stdout, stderr in $work/out,
#   $work/err) and checks its exit code;  err_has TEXT  checks the last run's stderr;
#   finish NAME  exits with the verdict.
work=$(mktemp -d)
trap 'chmod -R u+w "$work" 2>/dev/null; rm -rf "$work"' EXIT  # tests make read-only folders
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

expect() {
    local want=$1; shift
    "$@" >"$work/out" 2>"$work/err"
    local got=$?
    [ "$got" -eq "$want" ] || fail "exit $got, wanted $want: $*  ($(head -c 300 "$work/err"))"
}
err_has() { grep -qF -- "$1" "$work/err" || fail "stderr lacks '$1': $(head -c 300 "$work/err")"; }

finish() {
    if [ "$failures" -ne 0 ]; then
        echo "$failures failure(s)" >&2
        exit 1
    fi
    echo "$1: all checks passed"
}
