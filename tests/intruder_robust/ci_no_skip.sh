#!/usr/bin/env bash
# ci_no_skip.sh TESTS_DIR: the cross-checks against LAMMPS and VTK report themselves skipped
# (exit 77) when their tool is missing, but fail (exit 1) when CI=true, since CI installs both
# (tools/install-deps). Missing tools are simulated: TALUS_LMP=none, and python3 -S (no
# dist-packages, so no vtk module).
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
expect 77 "read_dump.sh without lmp" env -u CI TALUS_LMP=none "$tests/intruder_robust/read_dump.sh" /nonexistent
expect 1 "read_dump.sh without lmp, CI=true" env CI=true TALUS_LMP=none "$tests/intruder_robust/read_dump.sh" /nonexistent
for script in intruder_robust/read_frames.py io_vtk/read_with_vtk.py; do
  expect 77 "$script without vtk" env -u CI /usr/bin/python3 -S "$tests/$script" /nonexistent
  expect 1 "$script without vtk, CI=true" env CI=true /usr/bin/python3 -S "$tests/$script" /nonexistent
done
exit $status
