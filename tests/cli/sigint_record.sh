#!/usr/bin/env bash
# sigint_record.sh SACCADE OUT.srec: (run inside with_window.sh) records the test window, sends
# SIGINT after a second, and checks the recording was closed normally: exit 0 and an export without
# any damage message. Prints "closed intact: N frames" on success.
set -u
saccade="$1"; out="$2"
"$saccade" record --window "Saccade CLI Game" --seconds 30 -o "$out" >"$out.log" &
pid=$!
# SIGINT only once the recorder has said it is recording (its handler is installed by then).
for _ in $(seq 400); do grep -q "^recording" "$out.log" 2>/dev/null && break; sleep 0.05; done
sleep 0.5
kill -INT "$pid"
wait "$pid"
rc=$?
[ "$rc" = 0 ] || { echo "record exited $rc after SIGINT" >&2; exit 1; }
log=$("$saccade" export "$out" --png "$out.png" 2>&1) || { echo "$log" >&2; exit 1; }
case "$log" in *"no END"*|*damaged*|*truncated*) echo "$log" >&2; exit 1;; esac
echo "closed intact: $log"
