# CTest cases for the intruder program (examples/intruder): flags, outputs, saved beds, LAMMPS.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()

find_program(INTRUDER_TEST_PYTHON NAMES python3 HINTS /usr/bin)
set(tool $<TARGET_FILE:intruder>)
set(run_case ${CMAKE_CURRENT_SOURCE_DIR}/../cli_case.cmake)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

# intruder_case(NAME ARGS EXPECT_RC [STDOUT regex] [STDERR regex] [STDERR_ABSENT regex]
#               [ABSENT_PATH path] [ONE_ERROR_LINE])
# ARGS: the program's arguments separated by '|'. STDERR_ABSENT: stderr must not match it;
# ABSENT_PATH: removed before the run, must not exist after it.
# TOOL: another program than intruder (drag), named in the test's name.
function(intruder_case name arguments expect_rc)
  cmake_parse_arguments(PARSE_ARGV 3 opt "ONE_ERROR_LINE" "STDOUT;STDERR;STDERR_ABSENT;ABSENT_PATH;TOOL" "")
  set(program intruder)
  set(executable ${tool})
  if(DEFINED opt_TOOL)
    set(program ${opt_TOOL})
    set(executable $<TARGET_FILE:${opt_TOOL}>)
  endif()
  set(defines -DTOOL=${executable} "-DARGS=${arguments}" -DEXPECT_RC=${expect_rc})
  if(DEFINED opt_STDERR_ABSENT)
    list(APPEND defines "-DSTDERR_ABSENT_REGEX=${opt_STDERR_ABSENT}")
  endif()
  if(DEFINED opt_ABSENT_PATH)
    list(APPEND defines "-DABSENT_PATH=${opt_ABSENT_PATH}")
  endif()
  if(DEFINED opt_STDOUT)
    list(APPEND defines "-DSTDOUT_REGEX=${opt_STDOUT}")
  endif()
  if(DEFINED opt_STDERR)
    list(APPEND defines "-DSTDERR_REGEX=${opt_STDERR}")
  endif()
  if(opt_ONE_ERROR_LINE)
    list(APPEND defines -DONE_ERROR_LINE=ON)
  endif()
  add_test(NAME "${program} cli: ${name}" COMMAND ${CMAKE_COMMAND} ${defines} -P ${run_case})
  # The refusals share one --out: a case that takes its lock must not meet another holding it.
  string(FIND "${arguments}" "${work}/refused" shared_out)
  if(NOT shared_out EQUAL -1)
    set_tests_properties("${program} cli: ${name}" PROPERTIES RESOURCE_LOCK intruder_refused_out)
  endif()
endfunction()

set(out --out|${work}/refused)
intruder_case("--help exits 0" "--help" 0 STDOUT "--preset.*--amplitude.*--save-bed.*--sample-every")
intruder_case("unknown flag" "--no-such-flag" 2 STDERR "--no-such-flag" ONE_ERROR_LINE)
intruder_case("flag without value" "--amplitude" 2 STDERR "--amplitude" ONE_ERROR_LINE)
intruder_case("non-numeric --amplitude" "--amplitude|abc|${out}" 2 STDERR "--amplitude" ONE_ERROR_LINE)
intruder_case("non-finite --amplitude" "--amplitude|nan|${out}" 2 STDERR "^intruder: --amplitude: must be finite, got nan" ONE_ERROR_LINE)
intruder_case("stroke into a wall" "--amplitude|10|${out}" 2 STDERR "--amplitude.*stroke" ONE_ERROR_LINE)
intruder_case("zero --frequency" "--frequency|0|${out}" 2 STDERR "^intruder: --frequency: must be positive and finite, got 0" ONE_ERROR_LINE)
intruder_case("negative --duration" "--duration|-1|${out}" 2 STDERR "^intruder: --duration: must be finite and not negative, got -1" ONE_ERROR_LINE)
intruder_case("zero --dt" "--dt|0|${out}" 2 STDERR "^intruder: --dt: must be positive and finite, got 0" ONE_ERROR_LINE)
intruder_case("huge --dt" "--dt|0.01|${out}" 2 STDERR "--dt" ONE_ERROR_LINE)
intruder_case("zero --particles" "--particles|0|${out}" 2 STDERR "^intruder: --particles: must lie in 1..50000000, got 0" ONE_ERROR_LINE)
intruder_case("negative --particles" "--particles|-5|${out}" 2 STDERR "^intruder: --particles: must lie in 1..50000000, got -5" ONE_ERROR_LINE)
intruder_case("negative --width" "--width|-3|${out}" 2 STDERR "^intruder: --width: must be positive and finite, got -3" ONE_ERROR_LINE)
intruder_case("--width too narrow for the intruder" "--width|7|${out}" 2 STDERR "--width" ONE_ERROR_LINE)
intruder_case("--depth below the bed" "--depth|300|${out}" 2 STDERR "--depth.*does not fit" ONE_ERROR_LINE)
intruder_case("zero --depth" "--depth|0|${out}" 2 STDERR "^intruder: --depth: must be positive and finite, got 0" ONE_ERROR_LINE)
intruder_case("too few --particles for the width: no depth fits"
  "--particles|60|--width|10|--depth|4|${out}" 2 STDERR "^intruder: --particles: .*at least 93 discs" ONE_ERROR_LINE)
intruder_case("negative --bed-seed" "--bed-seed|-1|${out}" 2 STDERR "--bed-seed" ONE_ERROR_LINE)
intruder_case("zero --threads" "--threads|0|${out}" 2 STDERR "^intruder: --threads: must lie in 1..1024, got 0" ONE_ERROR_LINE)
intruder_case("too many --snapshots" "--snapshots|101|${out}" 2 STDERR "^intruder: --snapshots: must lie in 0..100, got 101" ONE_ERROR_LINE)
intruder_case("--sample-every below --dt" "--sample-every|1e-9|${out}" 2 STDERR "--sample-every" ONE_ERROR_LINE)
intruder_case("unknown --preset" "--preset|huge|${out}" 2 STDERR "--preset" ONE_ERROR_LINE)
intruder_case("missing --bed file" "--bed|${work}/no-such-bed.data|${out}" 2 STDERR "--bed" ONE_ERROR_LINE)
intruder_case("unwritable --out" "--out|/proc/intruder-cannot-write-here" 2 STDERR "--out" ONE_ERROR_LINE)
intruder_case("--save-bed into a missing directory" "--save-bed|${work}/no/such/dir/bed.data|${out}" 2 STDERR "--save-bed" ONE_ERROR_LINE)
intruder_case("--save-bed where no file can be created, refused before any work"
  "--save-bed|/proc/bed.data|${out}" 2 STDERR "^intruder: --save-bed: cannot write in '/proc': " ONE_ERROR_LINE ABSENT_PATH ${work}/refused)
intruder_case("--help shows the defaults" "--help" 0
  STDOUT "--duration FLOAT +simulated time [[]s[]] [(]demo 1, paper 10[)].*--bed TEXT +start from a saved bed [(]LAMMPS data file. default: prepare one.*--vtk-every FLOAT .*[(]default: none[)].*--dump-every FLOAT .*[(]default: none[)]")
intruder_case("--version" "--version" 0 STDOUT "^intruder [(]talus [0-9]+[.][0-9]+[.][0-9]+[)]")
intruder_case("--version" "--version" 0 STDOUT "^drag [(]talus [0-9]+[.][0-9]+[.][0-9]+[)]" TOOL drag)

# --print-config prints the resolved parameters (key=value, in this order) and exits 0 without
# running or writing anything: the presets' values without running them.
intruder_case("--preset paper --print-config gives the paper's values"
  "--preset|paper|--print-config|--out|${work}/print-config" 0
  STDOUT "preset=paper\nparticles=20000\nwidth_d=200\ndepth_d=37\nintruder_x_d=100\n.*amplitude=1\nfrequency=2[.]5\nduration=10\ndt=1e-06\nsteps=10000000\n.*young_modulus=5e[+]06\npoisson_ratio=0[.]45\ndamping_time=1[.]5e-06\ntangential_damping=10\nfriction_bed=0[.]3\nfriction_intruder=0[.]4\n"
  ABSENT_PATH ${work}/print-config)
intruder_case("--preset demo --print-config: the reduced bed at dt = 5e-7 s"
  "--preset|demo|--print-config|--out|${work}/print-config" 0
  STDOUT "preset=demo\nparticles=560\nwidth_d=30\ndepth_d=11\nintruder_x_d=8[.]63[0-9]*\n.*amplitude=1\nfrequency=2[.]5\nduration=1\ndt=5e-07\nsteps=2000000\n"
  ABSENT_PATH ${work}/print-config)
intruder_case("--print-config: flags override the preset"
  "--preset|paper|--particles|500|--dt|2e-7|--print-config|--out|${work}/print-config" 0
  STDOUT "preset=paper\nparticles=500\nwidth_d=200\n.*dt=2e-07\nsteps=50000000\n" ABSENT_PATH ${work}/print-config)
intruder_case("--print-config: diameters, densities, masses, wall friction"
  "--preset|paper|--print-config|--out|${work}/print-config" 0
  STDOUT "diameter_min=0[.]008\ndiameter_max=0[.]012\nbed_density=2500\nbed_disc_mass_mean_diameter=0[.]00130899[0-9]*\nintruder_density=1000\nintruder_mass=0[.]113097[0-9]*\n.*friction_wall=0[.]3\n"
  ABSENT_PATH ${work}/print-config)
intruder_case("--print-config still refuses bad values" "--dt|0|--print-config|${out}" 2 STDERR "--dt" ONE_ERROR_LINE)

# A tiny bed (150 discs, 12 d wide, intruder 5.5 d deep): prepare and save only.
set(tiny --particles|150|--width|12|--depth|5.5|--bed-seed|3|--quiet)
add_test(NAME "intruder cli: --duration 0 --save-bed prepares and saves the bed only"
  COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=${tiny}|--duration|0|--save-bed|${work}/tiny.data|--out|${work}/prepare"
          -DEXPECT_RC=0 -P ${run_case})
add_test(NAME "intruder cli: the prepared-only output"
  COMMAND ${INTRUDER_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py ${work}/prepare --bed-only
          --saved-bed ${work}/tiny.data --depth 5.5)
set_tests_properties("intruder cli: --duration 0 --save-bed prepares and saves the bed only" PROPERTIES
  FIXTURES_SETUP intruder_tiny_bed)
set_tests_properties("intruder cli: the prepared-only output" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed)

# Bed flags conflict with --bed.
intruder_case("--particles with --bed" "--bed|${work}/tiny.data|--particles|100|${out}" 2 STDERR "--particles" ONE_ERROR_LINE)
set_tests_properties("intruder cli: --particles with --bed" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed)

# A short run from the saved bed writes every promised file, column and key, and the pictures.
add_test(NAME "intruder cli: a tiny run from the saved bed"
  COMMAND ${CMAKE_COMMAND} -DTOOL=${tool}
          "-DARGS=--bed|${work}/tiny.data|--amplitude|0.2|--frequency|5|--duration|0.02|--snapshots|3|--quiet|--out|${work}/run"
          -DEXPECT_RC=0 -P ${run_case})
add_test(NAME "intruder cli: the run's outputs"
  COMMAND ${INTRUDER_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py ${work}/run --rows 21 --snapshots 3
          --pictures)
set_tests_properties("intruder cli: a tiny run from the saved bed" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed
  FIXTURES_SETUP intruder_tiny_run)
set_tests_properties("intruder cli: the run's outputs" PROPERTIES FIXTURES_REQUIRED intruder_tiny_run)

# --integrator verlet-implicit: the same run with the tangential force implicit, at its own step
# without --dt (2e-5 s up to 2 m/s), every promised file; an unknown integrator is refused.
add_test(NAME "intruder cli: a tiny run with --integrator verlet-implicit"
  COMMAND ${CMAKE_COMMAND} -DTOOL=${tool}
          "-DARGS=--bed|${work}/tiny.data|--integrator|verlet-implicit|--amplitude|0.2|--frequency|5|--duration|0.02|--snapshots|3|--quiet|--out|${work}/run-vif"
          -DEXPECT_RC=0 -P ${run_case})
add_test(NAME "intruder cli: the verlet-implicit run's outputs"
  COMMAND ${INTRUDER_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py ${work}/run-vif --rows 21 --snapshots 3
          --pictures)
set_tests_properties("intruder cli: a tiny run with --integrator verlet-implicit" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed
  FIXTURES_SETUP intruder_tiny_vif_run)
set_tests_properties("intruder cli: the verlet-implicit run's outputs" PROPERTIES FIXTURES_REQUIRED intruder_tiny_vif_run)
intruder_case("--integrator verlet-implicit --print-config: its step without --dt"
  "--preset|paper|--integrator|verlet-implicit|--print-config|--out|${work}/print-config" 0
  STDOUT "duration=10\ndt=2e-05\nsteps=500000\n.*integrator=verlet-implicit\n" ABSENT_PATH ${work}/print-config)
intruder_case("--integrator verlet-implicit above 2 m/s: 1e-5 s"
  "--preset|paper|--integrator|verlet-implicit|--amplitude|4|--frequency|8|--print-config|--out|${work}/print-config" 0
  STDOUT "dt=1e-05\n" ABSENT_PATH ${work}/print-config)
intruder_case("unknown --integrator" "--integrator|rk45|${out}" 2 STDERR "--integrator" ONE_ERROR_LINE)
intruder_case("a frequency the step cannot resolve" "--frequency|1e9|${out}" 2
  STDERR "^intruder: --frequency: f = 1e[+]09 Hz: its period 1/f spans 0[.]002 steps" ONE_ERROR_LINE)

# An installed program, its prefix moved, finds its plotting script (share/talus/, relative to bin/).
add_test(NAME "intruder cli: installed and moved, it draws its pictures; a missing python is named"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_plots.sh ${CMAKE_BINARY_DIR} ${work}/tiny.data ${work}/installed)
set_tests_properties("intruder cli: installed and moved, it draws its pictures; a missing python is named" PROPERTIES
  FIXTURES_REQUIRED intruder_tiny_bed)

# The progress line on stderr (simulated time, %, steps/s, ETA; the last one is always printed) and
# --quiet turning it off: 2000 steps from the saved bed.
set(progress_line "intruder: run +t = 0[.]0010 / 0[.]001 s +100[.]0 % +[0-9]+ steps/s +ETA [0-9]+s")
intruder_case("progress line on stderr"
  "--bed|${work}/tiny.data|--amplitude|0.2|--frequency|5|--duration|0.001|--snapshots|0|--no-plots|--out|${work}/progress" 0
  STDERR "${progress_line}")
intruder_case("--quiet: no progress line"
  "--bed|${work}/tiny.data|--amplitude|0.2|--frequency|5|--duration|0.001|--snapshots|0|--no-plots|--quiet|--out|${work}/quiet" 0
  STDERR_ABSENT "steps/s|ETA|intruder: run")
set_tests_properties("intruder cli: progress line on stderr" "intruder cli: --quiet: no progress line" PROPERTIES
  FIXTURES_REQUIRED intruder_tiny_bed)

# The figure step says the command it runs (one line on stderr, not with --quiet); --no-plots
# skips the step.
intruder_case("the figure step names its command"
  "--bed|${work}/tiny.data|--amplitude|0.2|--frequency|5|--duration|0.002|--snapshots|1|--out|${work}/figures" 0
  STDERR "\nintruder: pictures: '[^'\n]*python[^'\n]*' '[^'\n]*plot_intruder[.]py' '${work}/figures' [(]--no-plots skips them[)]\n")
intruder_case("--no-plots: no figure step"
  "--bed|${work}/tiny.data|--amplitude|0.2|--frequency|5|--duration|0.002|--snapshots|1|--no-plots|--out|${work}/no-figures" 0
  STDERR_ABSENT "pictures|plot_intruder")
set_tests_properties("intruder cli: the figure step names its command" "intruder cli: --no-plots: no figure step" PROPERTIES
  FIXTURES_REQUIRED intruder_tiny_bed)

# The real LAMMPS reads the saved bed: same diameters, masses, positions, velocities, types; and the
# project's LAMMPS reference input (walls at xlo/xhi, floor at ylo) runs on it. Skipped (exit 77)
# without lmp, except where CI=true: CI installs it (tools/install-deps), so there a missing lmp
# fails the test (a missing python3 too).
find_program(INTRUDER_TEST_LMP NAMES lmp lmp_serial lmp_stable)
add_test(NAME "intruder cli: LAMMPS reads the saved bed"
  COMMAND ${INTRUDER_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps_round_trip.py ${work}/tiny.data
          ${work}/lammps "${INTRUDER_TEST_LMP}" ${PROJECT_SOURCE_DIR}/tools/lammps-bed.in)
set_tests_properties("intruder cli: LAMMPS reads the saved bed" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed
  SKIP_RETURN_CODE 77)

# With CI=true a missing lmp fails the LAMMPS check above instead of skipping it
# (checked by tests/programs/intruder_robust/ci_no_skip.sh with the other cross-checks).

# drag: the same program with the intruder dragged (examples/drag). Its drive flags are its own;
# the oscillation's are unknown to it.
intruder_case("--help names --speed and --ramp-time" "--help" 0 STDOUT "--speed.*--ramp-time" TOOL drag)
intruder_case("--frequency is not a drag's flag" "--frequency|5|${out}" 2 STDERR "--frequency" ONE_ERROR_LINE TOOL drag)
intruder_case("non-finite --speed" "--speed|inf|${out}" 2 STDERR "^drag: --speed: must be finite, got inf" ONE_ERROR_LINE TOOL drag)
intruder_case("negative --ramp-time" "--ramp-time|-0.1|${out}" 2
  STDERR "^drag: --ramp-time: must be finite and not negative, got -0[.]1" ONE_ERROR_LINE TOOL drag)
intruder_case("a drag into the wall" "--speed|1|${out}" 2
  STDERR "^drag: --speed: the drag v [(]T - ramp time / 2[)] = 97[.]5 d from x0 = 5[.]25 d brings the intruder within 1 d of a wall" ONE_ERROR_LINE TOOL drag)
intruder_case("--print-config: the drag's presets" "--preset|paper|--print-config|--out|${work}/print-config" 0
  STDOUT "preset=paper\nparticles=20000\nwidth_d=200\ndepth_d=37\nintruder_x_d=63[.]125\n.*motion=drag\nspeed=0[.]5\nramp_time=0[.]05\nduration=1[.]5\n"
  ABSENT_PATH ${work}/print-config TOOL drag)
# A short drag from the saved bed: x and v_x follow the ramp exactly; the outputs and pictures.
add_test(NAME "drag cli: a tiny drag from the saved bed"
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:drag>
          "-DARGS=--bed|${work}/tiny.data|--speed|-0.2|--ramp-time|0.005|--duration|0.02|--snapshots|2|--quiet|--out|${work}/drag"
          -DEXPECT_RC=0 -P ${run_case})
add_test(NAME "drag cli: the drag's outputs"
  COMMAND ${INTRUDER_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py ${work}/drag --rows 21 --snapshots 2 --pictures)
set_tests_properties("drag cli: a tiny drag from the saved bed" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed
  FIXTURES_SETUP drag_tiny_run)
set_tests_properties("drag cli: the drag's outputs" PROPERTIES FIXTURES_REQUIRED drag_tiny_run)
# The bodies' flags: the intruder's mass belongs to the bed (a bed file fixes it); its own E; a kick.
intruder_case("--intruder-mass with --bed" "--bed|${work}/tiny.data|--intruder-mass|0.3|${out}" 2
  STDERR "^drag: --intruder-mass: the bed file fixes the intruder's mass; drop --intruder-mass or --bed" ONE_ERROR_LINE TOOL drag)
set_tests_properties("drag cli: --intruder-mass with --bed" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed)
intruder_case("zero --intruder-young-modulus" "--intruder-young-modulus|0|${out}" 2
  STDERR "^drag: --intruder-young-modulus: must be positive and finite, got 0" ONE_ERROR_LINE TOOL drag)
intruder_case("negative --kick-seed" "--kick-seed|-1|${out}" 2
  STDERR "^drag: --kick-seed: must lie in 0..1000000000, got -1" ONE_ERROR_LINE TOOL drag)
intruder_case("--print-config: the E test's intruder"
  "--preset|paper|--intruder-mass|0.3|--intruder-young-modulus|7e10|--kick-seed|2|--print-config|--out|${work}/print-config" 0
  STDOUT "seed=1\nkick_seed=2\nkick=0[.]01\n.*intruder_density=2652[.]58[0-9]*\nintruder_mass=0[.]3\n.*young_modulus=5e[+]06\n.*intruder_young_modulus=7e[+]10\n"
  ABSENT_PATH ${work}/print-config TOOL drag)
# The same tiny drag, kicked (seed 1) and with a 70 GPa intruder: it leaves the plain drag's path.
add_test(NAME "drag cli: a kicked drag with a rigid intruder"
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:drag>
          "-DARGS=--bed|${work}/tiny.data|--speed|-0.2|--ramp-time|0.005|--duration|0.02|--snapshots|0|--no-plots|--kick-seed|1|--intruder-young-modulus|7e10|--quiet|--out|${work}/drag-kick"
          -DEXPECT_RC=0 -P ${run_case})
add_test(NAME "drag cli: the kicked drag left the plain drag's path"
  COMMAND ${INTRUDER_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_kick.py ${work}/drag ${work}/drag-kick 1)
set_tests_properties("drag cli: a kicked drag with a rigid intruder" PROPERTIES FIXTURES_REQUIRED intruder_tiny_bed
  FIXTURES_SETUP drag_kicked_run)
set_tests_properties("drag cli: the kicked drag left the plain drag's path" PROPERTIES
  FIXTURES_REQUIRED "drag_kicked_run;drag_tiny_run")
# tools/plot_drag_lift.py: known lifts from hand-made drags, bad input refused, and the tiny drag
# plots; with Debian's Python (python3-matplotlib, which tools/install-deps installs), left out
# with a note where matplotlib is not importable.
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(no_matplotlib EQUAL 0)
  add_test(NAME "drag cli: plot_drag_lift.py gives the lift per distance against the speed"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/drag_lift.sh /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools ${work}/drag-lift ${work}/drag)
  set_tests_properties("drag cli: plot_drag_lift.py gives the lift per distance against the speed" PROPERTIES
    FIXTURES_REQUIRED drag_tiny_run)
else()
  message(STATUS "talus: /usr/bin/python3 cannot import matplotlib: the plot_drag_lift.py test is left out")
endif()
