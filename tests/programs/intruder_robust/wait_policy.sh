#!/bin/bash
# Several threads get bounded OpenMP spinning unless the caller chose the waits
# (examples/common/openmp_waits.hpp): the program restarts itself with GOMP_SPINCOUNT=20000, or
# with passive waits when the machine is busy.
set -u
tool=$1
fail() { echo "FAIL: $*"; exit 1; }
waits_of() { sed -n 's/^omp_waits=//p'; }
clean=(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT)
got=$("${clean[@]}" "$tool" --print-config --threads 2 --out /nonexistent/x | waits_of)
# Bounded spinning, or passive waits where the machine is busy (wait_policy_busy.sh tests that side).
[ "$got" = GOMP_SPINCOUNT=20000 ] || [ "$got" = OMP_WAIT_POLICY=passive ] ||
  fail "2 threads, nothing set: expected GOMP_SPINCOUNT=20000 or OMP_WAIT_POLICY=passive, got '$got'"
got=$("${clean[@]}" "$tool" --print-config --threads 1 --out /nonexistent/x | waits_of)
[ "$got" = default ] || fail "1 thread: expected no restart (default), got '$got'"
got=$("${clean[@]}" OMP_WAIT_POLICY=passive "$tool" --print-config --threads 2 --out /nonexistent/x | waits_of)
[ "$got" = OMP_WAIT_POLICY=passive ] || fail "a policy the caller set must be kept, got '$got'"
got=$("${clean[@]}" GOMP_SPINCOUNT=7 "$tool" --print-config --threads 2 --out /nonexistent/x | waits_of)
[ "$got" = GOMP_SPINCOUNT=7 ] || fail "a spin count the caller set must be kept, got '$got'"
[ ! -e /nonexistent/x ] || fail "--print-config created the output directory"
# A bad value is refused before any restart: one line, exit 2, nothing written.
out=$("${clean[@]}" "$tool" --threads 2 --amplitude nan --out /tmp/never-created-wait-policy 2>&1); rc=$?
[ $rc -eq 2 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "bad value with 2 threads: rc $rc, output '$out'"
[ ! -e /tmp/never-created-wait-policy ] || fail "a refused run left its output directory"
echo "OpenMP waits: bounded spinning or passive waits for 2 threads, the caller's choice kept, none for 1 thread"
