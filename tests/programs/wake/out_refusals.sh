#!/usr/bin/env bash
# out_refusals.sh CASE WAKE BED WORK: a --out that wake cannot use is refused before any work, in one
# line with exit code 2, and nothing is written there.
#   locked     WORK/out/.run.lock is held (flock(1), as a running wake holds it); once free, the run goes ahead
#   read-only  WORK/out exists without write permission (exit 77, skipped, as root: root writes there)
set -uo pipefail
case=$1 wake=$2 bed=$3 work=$4
out=$work/out
rm -rf "$work"
mkdir -p "$out"
args=(--bed "$bed" --amplitude 0.1 --frequency 20 --duration 0.005 --samples-per-period 20 --out "$out")

case $case in
locked)
  echo 4242 >"$out/.run.lock"  # the pid a holder writes; the message names it
  exec 9<"$out/.run.lock"
  flock -n 9 || { echo "FAIL: cannot take the lock" >&2; exit 1; }  # held by this script, as a running wake holds it
  expected="^wake: --out: '$out' is in use by another run \(pid 4242\): wait for it to finish or choose another --out$"
  ;;
read-only)
  if [[ $(id -u) -eq 0 ]]; then
    echo "SKIP: running as root, which can write into a read-only folder; run as a normal user to test this"
    exit 77
  fi
  chmod a-w "$out"
  trap 'chmod u+w "$out"' EXIT
  expected="^wake: --out: cannot write in '$out': Permission denied$"
  ;;
*)
  echo "unknown case $case" >&2
  exit 2
  ;;
esac

timeout 60 "$wake" "${args[@]}" >"$work/stdout" 2>"$work/stderr" 9<&-
rc=$?
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
[[ $rc -eq 2 ]] || fail "exit code $rc, expected 2"
[[ $(wc -l <"$work/stderr") -eq 1 ]] || fail "stderr is not one line"
grep -Eq "$expected" "$work/stderr" || fail "stderr does not match $expected"
[[ ! -s $work/stdout ]] || fail "stdout not empty"
[[ ! -e $out/wake.csv && ! -e $out/summary.json ]] || fail "files written into the refused --out"
if [[ $status -ne 0 ]]; then
  echo "stderr: $(cat "$work/stderr")" >&2
  exit 1
fi
if [[ $case == locked ]]; then  # the holder gone, the same command runs
  exec 9<&-
  "$wake" "${args[@]}" --quiet || { echo "FAIL: no run once the lock is free" >&2; exit 1; }
  [[ -s $out/wake.csv ]] || { echo "FAIL: no wake.csv once the lock is free" >&2; exit 1; }
fi
echo "$case --out refused before any work: $(cat "$work/stderr")"
