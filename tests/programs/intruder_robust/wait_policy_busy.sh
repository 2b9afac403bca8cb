#!/usr/bin/env bash
# wait_policy_busy.sh INTRUDER: with every core taken (one busy loop per core, started here),
# 2 threads restart with passive OpenMP waits rather than bounded spinning
# (examples/common/openmp_waits.hpp); a choice of the caller is still kept.
set -u
tool=$1
fail() { echo "FAIL: $*"; exit 1; }
waits_of() { sed -n 's/^omp_waits=//p'; }
clean=(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done' EXIT
for ((k = 0; k < $(getconf _NPROCESSORS_ONLN); ++k)); do
  sh -c 'while :; do :; done' &
  pids+=($!)
done
sleep 0.2
got=$("${clean[@]}" "$tool" --print-config --threads 2 --out /nonexistent/x | waits_of)
[ "$got" = OMP_WAIT_POLICY=passive ] || fail "2 threads, all cores busy: expected OMP_WAIT_POLICY=passive, got '$got'"
got=$("${clean[@]}" GOMP_SPINCOUNT=7 "$tool" --print-config --threads 2 --out /nonexistent/x | waits_of)
[ "$got" = GOMP_SPINCOUNT=7 ] || fail "a spin count the caller set must be kept, got '$got'"
got=$("${clean[@]}" "$tool" --print-config --threads 1 --out /nonexistent/x | waits_of)
[ "$got" = default ] || fail "1 thread: expected no restart (default), got '$got'"
echo "OpenMP waits: passive for 2 threads on a busy machine, the caller's choice kept"
