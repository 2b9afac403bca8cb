# CTest cases for the intruder program's checkpoint/resume, VTK and LAMMPS dump output, the
# time-step check and flag validation (examples/intruder/robust_run.hpp, docs/robustness.md).
# examples/ is added after tests/: the intruder target is not defined yet here, but
# $<TARGET_FILE:intruder> resolves at generate time.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()

set(tool $<TARGET_FILE:intruder>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(here ${CMAKE_CURRENT_SOURCE_DIR})

# A small settled bed shared by the cases (250 discs, 20 d wide).
add_test(NAME "intruder robust: prepare a bed"
         COMMAND ${CMAKE_COMMAND} -E env ${here}/prepare_bed.sh ${tool} ${work})
set_tests_properties("intruder robust: prepare a bed" PROPERTIES FIXTURES_SETUP intruder_robust_bed)

add_test(NAME "intruder robust: SIGKILL then --resume ends bit-identical (trajectory, dump, VTK, snapshots, final state)"
         COMMAND ${here}/kill_resume.sh ${tool} ${work})
set_tests_properties("intruder robust: SIGKILL then --resume ends bit-identical (trajectory, dump, VTK, snapshots, final state)"
                     PROPERTIES FIXTURES_REQUIRED intruder_robust_bed FIXTURES_SETUP intruder_robust_run)

add_test(NAME "intruder robust: bad flags exit 2 with one line naming the flag, no outputs"
         COMMAND ${here}/bad_flags.sh ${tool} ${work})
set_tests_properties("intruder robust: bad flags exit 2 with one line naming the flag, no outputs"
                     PROPERTIES FIXTURES_REQUIRED "intruder_robust_bed;intruder_robust_run")

# Skipped (exit 77) without python3-vtk9 or lmp, except where CI=true: CI installs both
# (tools/install-deps), so there a missing tool fails the test (a missing /usr/bin/python3 too).
if(EXISTS /usr/bin/python3 OR "$ENV{CI}" STREQUAL "true")
  add_test(NAME "intruder robust: VTK frames read by vtkXMLPolyDataReader (python3-vtk9)"
           COMMAND /usr/bin/python3 ${here}/read_frames.py ${work}/full)
  set_tests_properties("intruder robust: VTK frames read by vtkXMLPolyDataReader (python3-vtk9)"
                       PROPERTIES FIXTURES_REQUIRED intruder_robust_run SKIP_RETURN_CODE 77)
endif()
# The drag program (examples/drag) shares the run: its SIGKILL/--resume is bit-identical too, and
# its checkpoint is not the oscillation's.
add_test(NAME "drag robust: SIGKILL then --resume ends bit-identical, and intruder --resume refuses the drag's checkpoint"
         COMMAND ${here}/drag_resume.sh $<TARGET_FILE:drag> ${tool} ${work})
set_tests_properties("drag robust: SIGKILL then --resume ends bit-identical, and intruder --resume refuses the drag's checkpoint"
                     PROPERTIES FIXTURES_REQUIRED intruder_robust_bed ENVIRONMENT "OMP_WAIT_POLICY=passive")

add_test(NAME "intruder robust: particles.dump read by LAMMPS read_dump"
         COMMAND ${here}/read_dump.sh ${work})
set_tests_properties("intruder robust: particles.dump read by LAMMPS read_dump"
                     PROPERTIES FIXTURES_REQUIRED intruder_robust_run SKIP_RETURN_CODE 77)

add_test(NAME "intruder robust: a blow-up stops with a diagnostic, writes the last good state, exits non-zero"
         COMMAND ${here}/blow_up.sh ${tool} ${work})
set_tests_properties("intruder robust: a blow-up stops with a diagnostic, writes the last good state, exits non-zero"
                     PROPERTIES FIXTURES_REQUIRED intruder_robust_bed)

# With CI=true a missing lmp or python3-vtk9 fails the cross-checks above instead of skipping them.
if(EXISTS /usr/bin/python3)
  add_test(NAME "intruder robust: without lmp or vtk the cross-checks skip (77), with CI=true they fail"
           COMMAND ${here}/ci_no_skip.sh ${PROJECT_SOURCE_DIR}/tests)
endif()

# Program-level determinism of the bed preparation: 1 and 2 threads give the same bed file.
add_test(NAME "intruder robust: a bed prepared on 1 and on 2 threads is byte-identical"
         COMMAND ${here}/bed_threads.sh ${tool} ${CMAKE_CURRENT_BINARY_DIR}/bed-threads)
# Passive OpenMP waits: spinning threads starve each other on a loaded 2-core machine.
set_tests_properties("intruder robust: a bed prepared on 1 and on 2 threads is byte-identical"
                     PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

add_test(NAME "intruder robust: several threads restart with bounded OpenMP spinning unless the caller chose the waits"
         COMMAND ${here}/wait_policy.sh ${tool})

add_test(NAME "intruder robust: a bed with coincident or overlapping discs is refused at load, exit 2, one line, no trajectory"
         COMMAND ${here}/overlapping_bed.sh ${tool} ${PROJECT_SOURCE_DIR}/tests/programs/phase_diagram/tiny_bed.data
                 ${CMAKE_CURRENT_BINARY_DIR}/overlapping-bed)

# Busy loops on every core for a fraction of a second: run alone, so that no other case shares them.
add_test(NAME "intruder robust: several threads on a busy machine restart with passive OpenMP waits"
         COMMAND ${here}/wait_policy_busy.sh ${tool})
set_tests_properties("intruder robust: several threads on a busy machine restart with passive OpenMP waits"
                     PROPERTIES RUN_SERIAL TRUE)

# Signals, --resume FILE alone, one run per --out, an earlier run's outputs cleared.
add_test(NAME "intruder robust: SIGTERM INT HUP checkpoint and exit 128+n, --resume FILE alone finishes byte-identical, busy --out refused"
         COMMAND ${here}/interrupt_resume.sh ${tool} ${work})
set_tests_properties("intruder robust: SIGTERM INT HUP checkpoint and exit 128+n, --resume FILE alone finishes byte-identical, busy --out refused"
                     PROPERTIES FIXTURES_REQUIRED intruder_robust_bed)

# On a terminal: the progress line unpadded, an error on a line of its own.
add_test(NAME "intruder robust: on a terminal the progress line is unpadded and an error starts its own line"
         COMMAND ${here}/terminal_progress.sh ${tool} ${work})
set_tests_properties("intruder robust: on a terminal the progress line is unpadded and an error starts its own line"
                     PROPERTIES FIXTURES_REQUIRED intruder_robust_bed SKIP_RETURN_CODE 77)
