#!/usr/bin/env bash
# ci_no_skip.sh TESTS_DIR: the cross-checks against LAMMPS and VTK (programs/intruder_robust, io/vtk and
# programs/intruder's LAMMPS round trip) report themselves skipped (exit 77) when their tool is
# missing, but fail (exit 1) when CI=true, since CI installs both (tools/install-deps). Missing
# tools are simulated: TALUS_LMP=none, python3 -S (no dist-packages, so no vtk module) and a
# missing or empty lmp path.
set -uo pipefail
tests=$1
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
expect 77 "read_dump.sh without lmp" env -u CI TALUS_LMP=none "$tests/programs/intruder_robust/read_dump.sh" /nonexistent
expect 1 "read_dump.sh without lmp, CI=true" env CI=true TALUS_LMP=none "$tests/programs/intruder_robust/read_dump.sh" /nonexistent
# programs/intruder's LAMMPS round trip: lmp missing as a path that does not exist, or an empty one
# (as find_program may leave it).
for lmp in /nonexistent/lmp ""; do
  expect 77 "programs/intruder/lammps_round_trip.py without lmp ('$lmp')" \
    env -u CI /usr/bin/python3 "$tests/programs/intruder/lammps_round_trip.py" /nonexistent.data /nonexistent "$lmp"
  expect 1 "programs/intruder/lammps_round_trip.py without lmp ('$lmp'), CI=true" \
    env CI=true /usr/bin/python3 "$tests/programs/intruder/lammps_round_trip.py" /nonexistent.data /nonexistent "$lmp"
done
for script in programs/intruder_robust/read_frames.py io/vtk/read_with_vtk.py; do
  expect 77 "$script without vtk" env -u CI /usr/bin/python3 -S "$tests/$script" /nonexistent
  expect 1 "$script without vtk, CI=true" env CI=true /usr/bin/python3 -S "$tests/$script" /nonexistent
done
exit $status
