# CTest cases of the phase_diagram sweep (examples/phase_diagram): bad input, the cavity-model
# numbers, resume, and an MPI run (2 ranks) that must give the serial results.csv byte for byte.
# The fixture bed (150 discs, width 12 d) keeps each case to a few seconds.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()
# The same search as examples/phase_diagram: the MPI case runs only when the tool is built with MPI.
find_package(MPI COMPONENTS CXX QUIET)
set(mpiexec "")
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  set(mpiexec ${MPIEXEC_EXECUTABLE})
endif()

set(tool $<TARGET_FILE:phase_diagram>)
set(bed ${CMAKE_CURRENT_SOURCE_DIR}/tiny_bed.data)
set(work ${CMAKE_CURRENT_BINARY_DIR})

function(pd_case name arguments expect_rc)
  cmake_parse_arguments(PARSE_ARGV 3 opt "" "STDOUT;STDERR;FRESH_DIR" "")
  set(defines -DTOOL=${tool} "-DARGS=${arguments}" -DEXPECT_RC=${expect_rc})
  if(DEFINED opt_FRESH_DIR)
    list(APPEND defines "-DFRESH_DIR=${opt_FRESH_DIR}")
  endif()
  if(DEFINED opt_STDOUT)
    list(APPEND defines "-DSTDOUT_REGEX=${opt_STDOUT}")
  endif()
  if(DEFINED opt_STDERR)
    list(APPEND defines "-DSTDERR_REGEX=${opt_STDERR}")
  endif()
  add_test(NAME "phase_diagram cli: ${name}" COMMAND ${CMAKE_COMMAND} ${defines} -P ${CMAKE_CURRENT_SOURCE_DIR}/../cli_case.cmake)
endfunction()

pd_case("--help exits 0" "--help" 0 STDOUT "--amplitudes")
pd_case("--version" "--version" 0 STDOUT "^phase_diagram \\(talus ${PROJECT_VERSION}\\)\n$")
# --theory --out at a file: refused before the numbers are printed (nothing on stdout).
set(a_file ${work}/CTestTestfile.cmake)  # a regular file that exists when the tests run
pd_case("--theory --out at a file" "--theory|--out|${a_file}" 2 STDOUT "^$"
  STDERR "^phase_diagram: --out: '[^\n]*CTestTestfile.cmake' is a file, not a directory\n$")
pd_case("--out under a file" "--bed|${bed}|--amplitudes|0.1|--frequencies|5|--duration|0.002|--out|${a_file}/sweep" 2
  STDERR "^phase_diagram: --out: cannot create directory '[^\n]*CTestTestfile.cmake/sweep': Not a directory\n$")
pd_case("non-numeric --amplitudes" "--amplitudes|1,x" 2 STDERR "^phase_diagram: --amplitudes: 'x' is not a finite number\n$")
pd_case("zero frequency" "--frequencies|0,1" 2 STDERR "^phase_diagram: --frequencies: values must be positive, got 0\n$")
pd_case("--contact lammps-granular needs verlet-implicit" "--contact|lammps-granular" 2
  STDERR "^phase_diagram: --contact: lammps-granular runs with --integrator verlet-implicit only\n$")
pd_case("--dashpot-damping below zero" "--contact|lammps-granular|--integrator|verlet-implicit|--dashpot-damping|-1" 2
  STDERR "^phase_diagram: --dashpot-damping: must be finite and not negative, got -1\n$")
pd_case("--seeds 0" "--seeds|0" 2 STDERR "^phase_diagram: --seeds: must lie in 1..10000, got 0\n$")
pd_case("--threads-per-run 0" "--threads-per-run|0" 2 STDERR "^phase_diagram: --threads-per-run: must lie in 1..1024, got 0\n$")
# The time-step check (examples/common/time_step_check.hpp) on the planned 20,000-disc bed, before
# preparing it (the timeout fails a preparation): refused with the recommended dt; dt >= t_c even
# with --force; --force runs a refused dt on the tiny bed, warned. Flags named as flags.
pd_case("--dt refused before preparing, with the recommended dt" "--dt|5e-5|--amplitudes|1" 2
  STDERR "^phase_diagram: --dt: 5e-05 s resolves the shortest contact .*recommended dt <= 2\\.04e-05 s \\(--force runs it anyway\\)\n$")
set_tests_properties("phase_diagram cli: --dt refused before preparing, with the recommended dt" PROPERTIES TIMEOUT 30)
pd_case("--dt at the contact time refused even with --force" "--dt|1e-3|--force" 2
  STDERR "^phase_diagram: --dt: 0\\.001 s is not shorter than the shortest contact itself .*not even with --force: recommended dt <= 1\\.55e-05 s\n$")
set_tests_properties("phase_diagram cli: --dt at the contact time refused even with --force" PROPERTIES TIMEOUT 30)
pd_case("--force runs a refused --dt, warned" "--bed|${bed}|--dt|5e-5|--force|--amplitudes|0.1|--frequencies|5|--duration|0.002|--sample-every|5e-4|--out|${work}/forced|--quiet" 0
  STDERR "^phase_diagram: warning: --force: 5e-05 s resolves the shortest contact .*recommended dt <= 2\\.04e-05 s\n")
# --integrator: an unknown one refused; verlet-implicit runs a tiny sweep at its own step (2e-5 s
# up to 2 m/s) and says so in the run's summary.
pd_case("unknown --integrator" "--integrator|rk45" 2 STDERR "^phase_diagram: --integrator")
add_test(NAME "phase_diagram cli: --integrator verlet-implicit runs at its own step and names it"
  COMMAND bash -c "rm -rf '${work}/vif' && '${tool}' --bed '${bed}' --integrator verlet-implicit --amplitudes 0.2 --frequencies 10 --duration 0.004 --sample-every 5e-4 --out '${work}/vif' --quiet && grep -q '\"integrator\": \"verlet-implicit\"' '${work}/vif/runs/A0.2_f10_s0/summary.json' && grep -q '\"dt\": 2e-05' '${work}/vif/runs/A0.2_f10_s0/summary.json' && grep -q '\"friction_unconverged_steps\": 0' '${work}/vif/runs/A0.2_f10_s0/summary.json'")
pd_case("--checkpoint-every below --dt" "--bed|${bed}|--amplitudes|0.2|--frequencies|10|--checkpoint-every|1e-8" 2
  STDERR "^phase_diagram: --checkpoint-every: 1e-08 s is shorter than --dt \\(5e-07 s\\): give at least --dt, or 0 for no checkpoints\n$")
pd_case("a frequency the step cannot resolve" "--bed|${bed}|--amplitudes|0.2|--frequencies|10,1e9" 2
  STDERR "^phase_diagram: --frequencies: f = 1e\\+09 Hz: its period 1/f spans 0.002 steps of dt = 5e-07 s, fewer than 20; lower f or dt\n$")
pd_case("--young-modulus named as its flag" "--young-modulus|-1" 2 STDERR "^phase_diagram: --young-modulus: must be positive and finite, got -1\n$")
pd_case("--theory-D named as its flag" "--theory|--theory-D|0" 2 STDERR "^phase_diagram: --theory-D: must be positive and finite, got 0\n$")
pd_case("unreadable --bed" "--bed|/nonexistent/bed.data" 2 STDERR "^phase_diagram: --bed: cannot read")
pd_case("--bed with --particles" "--bed|${bed}|--particles|100" 2 STDERR "^phase_diagram: --particles: the bed file fixes the bed")
pd_case("--ensemble unknown" "--ensemble|foo" 2 STDERR "^phase_diagram: --ensemble: must be kick or beds")
pd_case("--bed with --intruder-diameter" "--bed|${bed}|--intruder-diameter|0.12" 2
  STDERR "^phase_diagram: --intruder-diameter: the bed file fixes the intruder; --resize-intruder resizes it\n$")
pd_case("--resize-intruder without --bed" "--resize-intruder|0.12" 2
  STDERR "^phase_diagram: --resize-intruder: resizes the intruder of a --bed \\(a prepared bed takes --intruder-diameter\\)\n$")
pd_case("--resize-intruder 0" "--bed|${bed}|--resize-intruder|0" 2 STDERR "^phase_diagram: --resize-intruder: must be positive and finite, got 0\n$")
pd_case("--mass-factor negative" "--mass-factor|-2" 2 STDERR "^phase_diagram: --mass-factor: must be positive and finite, got -2\n$")
pd_case("--initial-window 0" "--initial-window|0" 2 STDERR "^phase_diagram: --initial-window: must be positive and finite, got 0\n$")
pd_case("--disc-masses without --bed" "--disc-masses" 2 STDERR "^phase_diagram: --disc-masses: changes the bodies of a --bed\n$")
pd_case("--resettle without --bed" "--resettle|--mass-factor|2" 2 STDERR "^phase_diagram: --resettle: changes the bodies of a --bed\n$")
pd_case("--bed-settle-time without --bed-relaxation paper" "--bed-settle-time|1" 2
  STDERR "^phase_diagram: --bed-settle-time: times the relaxation of --bed-relaxation paper\n$")
pd_case("--bed-settle-time with --bed" "--bed|${bed}|--bed-settle-time|1" 2
  STDERR "^phase_diagram: --bed-settle-time: the bed file fixes the bed; drop it or --bed\n$")
pd_case("--bed-settle-time not positive" "--bed-relaxation|paper|--bed-settle-time|0" 2
  STDERR "^phase_diagram: --bed-settle-time: must be positive and finite, got 0\n$")
pd_case("--resettle with --resize-intruder" "--bed|${bed}|--resettle|--resize-intruder|0.07" 2
  STDERR "^phase_diagram: --resettle: --resize-intruder settles a bed of its own; give one of the two\n$")
add_test(NAME "phase_diagram cli: --disc-masses and --resettle settle the changed bed once, --lock-rotation keeps omega 0"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bodies.sh ${tool} ${bed} ${work}/bodies)
add_test(NAME "phase_diagram cli: verlet-implicit runs each amplitude at its own step, a given --dt every run"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/steps.sh ${tool} ${bed} ${work}/steps)
add_test(NAME "phase_diagram cli: --resize-intruder makes the resized bed once, and its runs are not the original bed's"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resize.sh ${tool} ${bed} ${work}/resize)
# The paper's numbers (section IV): f_c = 9.04 Hz, A_min = 0.54 m/s; g_c = 2 phi/(eps M) = 2*3/(0.5*0.113) = 106.19 m/s^2.
pd_case("theory, the paper's intruder" "--theory" 0
  STDOUT "f_c   = \\(alpha/2\\) sqrt\\(g/\\(2D\\)\\)  = 9\\.04[0-9]* Hz.*A_min = sqrt\\(g D / 2\\)           = 0\\.542[0-9]* m/s.*g_c   = 2 phi / \\(epsilon M\\)     = 106\\.19[0-9]* m/s")
# D -> 2D: f_c / sqrt(2) = 6.393 Hz, A_min * sqrt(2) = 0.7672 m/s; M -> 2M halves g_c.
pd_case("theory, 2D and 2M" "--theory|--theory-D|0.12|--theory-M|0.226" 0
  STDOUT "= 6\\.39[0-9]* Hz.*= 0\\.767[0-9]* m/s.*= 53\\.09[0-9]* m/s")
# The boundaries at each amplitude from a results.csv. The fixture's rates cross zero midway
# between 10 and 20 Hz: sinking at A = 1 m/s from 2 pi 15 Hz x 1 m/s = 94.2 +- 31.4 m/s^2, at
# A = 2 m/s from 188.5 +- 62.8; rising stops at 15 +- 5 Hz for both. A = 0.5 m/s rises at both of
# its frequencies: no boundary of either kind. The pending row (NaN rate) is left out.
pd_case("theory, the boundaries at each amplitude from a results.csv" "--theory|--theory-results|${CMAKE_CURRENT_SOURCE_DIR}/g_c_results.csv" 0
  STDOUT "from 8 runs: g_c = [^\n]*
  sinking boundary at each amplitude:
    at A = 0\\.5 m/s \\(2 runs\\): no g_c \\(samples: no sinking/non-sinking boundary[^\n]*\\)
    at A = 1 m/s \\(3 runs\\): g_c = 94\\.24[0-9]* \\+- 31\\.41[0-9]* m/s\\^2 \\(0 on the wrong side\\)
    at A = 2 m/s \\(3 runs\\): g_c = 188\\.49[0-9]* \\+- 62\\.83[0-9]* m/s\\^2 \\(0 on the wrong side\\)
  rising stops above, at each amplitude [^\n]*
    at A = 0\\.5 m/s \\(2 runs\\): no f_rise \\(samples: no rising/non-rising boundary inside the sampled range of f\\)
    at A = 1 m/s \\(3 runs\\): f_rise = 15 \\+- 5 Hz \\(0 on the wrong side\\)
    at A = 2 m/s \\(3 runs\\): f_rise = 15 \\+- 5 Hz \\(0 on the wrong side\\)
$")
pd_case("--rise-tolerance negative" "--theory|--rise-tolerance|-1" 2 STDERR "^phase_diagram: --rise-tolerance: must be finite and not negative, got -1\n$")

# Preparing a bed (an hour for a stiff one) shows each stage's kinetic energy against its target.
pd_case("bed preparation shows its progress" "--particles|150|--width|12|--depth|5|--amplitudes|0.1|--frequencies|5|--duration|0.002|--sample-every|5e-4|--progress-every|1e-9|--out|${work}/prep_progress" 0
  FRESH_DIR ${work}/prep_progress STDERR "phase_diagram: bed  pour        t = 0\\.001 s  E/particle = [0-9.]+e[-+][0-9]+ J \\(target 1e-07\\)  0s
.*phase_diagram: bed  relax .*phase_diagram: bed  rest check .*phase_diagram: bed ready in ")

# The sweep itself: serial, resumed, and over 2 MPI ranks.
set(sweep_args "--bed|${bed}|--amplitudes|0.1,0.3|--frequencies|5,2|--duration|0.004|--dt|5e-7|--sample-every|5e-4|--seeds|2|--kick|0.01|--quiet")
add_test(NAME "phase_diagram cli: sweep, resume, threads and MPI agree"
  COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=${sweep_args}" -DWORK=${work}/sweep
          -DMPIEXEC=${mpiexec} -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_case.cmake)

# --collect: results.csv of a sweep in progress (finished rows kept, the rest pending, nothing run).
add_test(NAME "phase_diagram cli: --collect writes the finished runs and marks the rest pending, running nothing"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/collect.sh ${tool} ${bed} ${work}/collect)

# Two invocations with overlapping grids: a run locked by a live process is left to it.
add_test(NAME "phase_diagram cli: a run locked by a live process is left to it, a stale lock is taken over"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lock.sh ${tool} ${bed} ${work}/lock)

# A run another invocation finished after this one made its list is skipped, not redone.
add_test(NAME "phase_diagram cli: a run finished by another invocation meanwhile is skipped, not redone"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/finished_meanwhile.sh ${tool} ${bed} ${work}/finished_meanwhile)

# A sweep killed in the middle of a run continues that run from its checkpoint, bit-identical.
add_test(NAME "phase_diagram cli: SIGKILL mid-run, the rerun continues from the run's checkpoint, identical results"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh ${tool} ${bed} ${work}/kill_resume)
# SIGTERM: the run in flight saves its state where it is; the rerun continues it, bit-identical.
add_test(NAME "phase_diagram cli: SIGTERM mid-run saves the run where it is, exit 143, the rerun continues it, identical results"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/term_resume.sh ${tool} ${bed} ${work}/term_resume)

# The plot scripts (tools/) on a tiny sweep, with Debian's Python (python3-matplotlib, which
# tools/install-deps installs); skipped, with a note, where matplotlib is not importable.
set(debian_python /usr/bin/python3)
execute_process(COMMAND ${debian_python} -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(no_matplotlib EQUAL 0)
  add_test(NAME "phase_diagram cli: compare_ensembles.py gives the means, errors and z of known ensembles"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_ensembles.sh ${debian_python} ${PROJECT_SOURCE_DIR}/tools ${work}/compare)
  add_test(NAME "phase_diagram cli: the plot scripts write every figure of a sweep and refuse bad input"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plots.sh ${tool} ${bed} ${work}/plots ${debian_python} ${PROJECT_SOURCE_DIR}/tools)
else()
  message(STATUS "talus: ${debian_python} cannot import matplotlib: the plot-script test is left out")
endif()

# tools/boundary.py (the boundary with statistical errors) on ensembles of known statistics.
add_test(NAME "phase_diagram cli: boundary.py finds known crossings within their errors and tests what is constant"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/boundary.sh ${work}/boundary)
set_tests_properties("phase_diagram cli: boundary.py finds known crossings within their errors and tests what is constant"
  PROPERTIES SKIP_RETURN_CODE 77)

# tools/lammps_vs_talus.py and tools/lammps-intruder.in: both ensembles run and compare; LAMMPS's
# intruder follows the prescribed v_x with y and rotation free.
add_test(NAME "phase_diagram cli: lammps_vs_talus.py compares two ensembles, the LAMMPS deck prescribes v_x only, the bed stays at rest"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lammps_vs_talus.sh ${CMAKE_BINARY_DIR} ${bed} ${work}/lammps_vs_talus)
set_tests_properties("phase_diagram cli: lammps_vs_talus.py compares two ensembles, the LAMMPS deck prescribes v_x only, the bed stays at rest"
  PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME "phase_diagram cli: the committed boundary tables are what boundary.py computes from the committed runs"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/committed_boundary.sh ${work}/committed_boundary)
set_tests_properties("phase_diagram cli: the committed boundary tables are what boundary.py computes from the committed runs"
  PROPERTIES SKIP_RETURN_CODE 77)
# tools/report.py: docs/reproduction.md is recomputed from the committed runs and its template.
add_test(NAME "phase_diagram cli: docs/reproduction.md is what tools/report.py computes from the committed data"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report.sh ${work}/report)
set_tests_properties("phase_diagram cli: docs/reproduction.md is what tools/report.py computes from the committed data"
  PROPERTIES SKIP_RETURN_CODE 77)
