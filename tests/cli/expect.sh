#!/usr/bin/env bash
# expect.sh RC PATTERN [FILE-THAT-MUST-EXIST|-] -- COMMAND...: runs COMMAND and checks its exit code
# is RC, that PATTERN (grep -E; "" for any) occurs in its stderr+stdout, that a failing command
# printed exactly one line on stderr, and that no Vulkan validation message appeared.
set -u
want_rc="$1"; pattern="$2"; must_exist="$3"; shift 3
[ "$1" = "--" ] && shift
out=$(mktemp); err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
timeout 120 "$@" >"$out" 2>"$err"
rc=$?
fail() { echo "FAIL: $*"; echo "--- command: $*"; echo "--- stdout:"; cat "$out"; echo "--- stderr:"; cat "$err"; exit 1; }
[ "$rc" = "$want_rc" ] || fail "exit code $rc, expected $want_rc"
if [ -n "$pattern" ] && ! cat "$out" "$err" | grep -Eq -- "$pattern"; then fail "output lacks /$pattern/"; fi
if [ "$want_rc" != 0 ]; then
  lines=$(wc -l <"$err")
  [ "$lines" = 1 ] || fail "a failing command must print one line on stderr, printed $lines"
fi
if grep -q "vulkan validation" "$err"; then fail "validation messages"; fi
if [ "$must_exist" != "-" ] && [ ! -s "$must_exist" ]; then fail "$must_exist was not written"; fi
echo "ok: rc=$rc"
