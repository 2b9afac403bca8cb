#!/usr/bin/env bash
# ci_no_skip.sh HERE: lammps_round_trip.py reports itself skipped (exit 77) when lmp is missing,
# but fails (exit 1) when CI=true, since CI installs LAMMPS (tools/install-deps). A missing lmp
# is simulated by a path that does not exist (and by an empty one, as find_program may leave it).
set -uo pipefail
here=$1
status=0
expect() {  # expect EXIT NAME COMMAND...
  local want=$1 name=$2
  shift 2
  "$@" >/dev/null 2>&1
  local rc=$?
  if [[ $rc -eq $want ]]; then
    echo "ok   $name: exit $rc"
  else
    echo "FAIL $name: exit $rc, expected $want" >&2
    status=1
  fi
}
for lmp in /nonexistent/lmp ""; do
  expect 77 "lammps_round_trip.py without lmp ('$lmp')" \
    env -u CI /usr/bin/python3 "$here/lammps_round_trip.py" /nonexistent.data /nonexistent "$lmp"
  expect 1 "lammps_round_trip.py without lmp ('$lmp'), CI=true" \
    env CI=true /usr/bin/python3 "$here/lammps_round_trip.py" /nonexistent.data /nonexistent "$lmp"
done
exit $status
