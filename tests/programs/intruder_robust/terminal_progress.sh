#!/usr/bin/env bash
# terminal_progress.sh INTRUDER WORK: on a terminal (script(1) gives the program one) the progress
# line is rewritten in place without padding to a fixed width, and an error that ends the run
# starts a line of its own instead of being appended to the progress line.
set -uo pipefail
tool=$1 work=$2
command -v script > /dev/null || { echo "SKIP: no script(1)"; exit 77; }
# Disc 1 thrown at the floor at 20 m/s: the run fails a few hundred steps in (blow_up.sh).
awk '/^# talus/ { next }
     /^Velocities/ { velocities = NR }
     velocities && NR == velocities + 2 { $3 = -20 }
     { print }' "$work/bed.data" > "$work/tty-thrown.data"
rm -rf "$work/tty" "$work/tty.log"
script -qefc "$(printf '%q ' "$tool" --bed "$work/tty-thrown.data" --frequency 10 --duration 0.01 --no-plots --out "$work/tty")" \
  "$work/tty.log" > /dev/null 2>&1
log=$(tr -d '\r' < "$work/tty.log")
failures=0
grep -q '^intruder: simulation failed: step ' <<< "$log" ||
  { echo "FAIL: the error does not start a line of its own:" >&2; cat -A "$work/tty.log" >&2; failures=1; }
grep -q 'ETA [^ ]*intruder:' <<< "$log" && { echo "FAIL: the error is appended to the progress line" >&2; failures=1; }
grep -qE 'intruder: run .*ETA [^ ]* {10,}' <<< "$log" && { echo "FAIL: the progress line is padded" >&2; cat -A "$work/tty.log" >&2; failures=1; }
grep -q 'intruder: run  t = ' <<< "$log" || { echo "FAIL: no progress line on the terminal" >&2; failures=1; }
[[ $failures -eq 0 ]] && echo "terminal: progress line unpadded; the error on its own line"
exit $failures
