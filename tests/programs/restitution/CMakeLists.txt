# CTest cases that run the restitution calibration tool (examples/restitution).
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()

set(tool $<TARGET_FILE:talus_example_restitution>)
set(run_case ${CMAKE_CURRENT_SOURCE_DIR}/../cli_case.cmake)

# restitution_case(NAME ARGS EXPECT_RC [STDOUT regex] [STDERR regex] [ONE_ERROR_LINE])
# ARGS: the tool's arguments separated by '|'.
function(restitution_case name arguments expect_rc)
  cmake_parse_arguments(PARSE_ARGV 3 opt "ONE_ERROR_LINE" "STDOUT;STDERR" "")
  set(defines -DTOOL=${tool} "-DARGS=${arguments}" -DEXPECT_RC=${expect_rc})
  if(DEFINED opt_STDOUT)
    list(APPEND defines "-DSTDOUT_REGEX=${opt_STDOUT}")
  endif()
  if(DEFINED opt_STDERR)
    list(APPEND defines "-DSTDERR_REGEX=${opt_STDERR}")
  endif()
  if(opt_ONE_ERROR_LINE)
    list(APPEND defines -DONE_ERROR_LINE=ON)
  endif()
  add_test(NAME "restitution cli: ${name}" COMMAND ${CMAKE_COMMAND} ${defines} -P ${run_case})
endfunction()

restitution_case("--help exits 0" "--help" 0 STDOUT "--target-e")
restitution_case("--version" "--version" 0 STDOUT "^restitution \\(talus ${PROJECT_VERSION}\\)\n$")
# The names every program gives these quantities, with their defaults in the help.
restitution_case("--help names --young-modulus and --damping-time with their defaults" "--help" 0
  STDOUT "--young-modulus FLOAT=5e\\+06 .*--damping-time FLOAT=1\\.5e-06[ \n]")
restitution_case("--young is not a flag" "--young|5e6" 2 STDERR "^restitution: The following arguments were not expected: 5e6 --young\n$" ONE_ERROR_LINE)
restitution_case("unknown flag" "--no-such-flag" 2 STDERR "--no-such-flag" ONE_ERROR_LINE)
restitution_case("negative --young-modulus" "--young-modulus|-1" 2 STDERR "^restitution: --young-modulus: must be positive and finite, got -1" ONE_ERROR_LINE)
restitution_case("--poisson above 0.5" "--poisson|0.7" 2 STDERR "^restitution: --poisson: must lie in \\(-1, 0\\.5\\), got 0\\.7" ONE_ERROR_LINE)
restitution_case("non-numeric --velocity" "--velocity|abc" 2 STDERR "--velocity" ONE_ERROR_LINE)
restitution_case("--velocity without value" "--velocity" 2 STDERR "--velocity" ONE_ERROR_LINE)
# "." stands for the "[" of "[0.05, 1)": an unmatched bracket would stop CMake splitting the arguments.
restitution_case("--target-e out of range" "--target-e|1.2" 2 STDERR "^restitution: --target-e: must lie in .0\\.05, 1\\), got 1\\.2" ONE_ERROR_LINE)
restitution_case("negative --damping-time" "--damping-time|-1e-6" 2 STDERR "^restitution: --damping-time: must be finite and not negative, got -1e-06" ONE_ERROR_LINE)
# An overlap beyond the radius is blamed on the flag that made it large, not always on --velocity.
restitution_case("--young-modulus too soft for the impact" "--young-modulus|1e-300" 2
  STDERR "^restitution: --young-modulus: 1e-300 Pa is too soft for this impact: the elastic overlap [^\n]* m would exceed the radius 0\\.005 m\n$" ONE_ERROR_LINE)
restitution_case("--velocity too fast for the material" "--velocity|1e6" 2
  STDERR "^restitution: --velocity: 1e\\+06 m/s is too fast for this material: the elastic overlap [^\n]* m would exceed the radius 0\\.005 m\n$" ONE_ERROR_LINE)
restitution_case("--density too heavy for the impact on a wall" "--wall|--density|1e12" 2
  STDERR "^restitution: --density: 1e\\+12 kg/m\\^3 is too heavy for this impact: the elastic overlap [^\n]* m would exceed the radius 0\\.005 m\n$" ONE_ERROR_LINE)
restitution_case("--diameter2 zero" "--diameter2|0" 2 STDERR "^restitution: --diameter2: must be positive and finite, got 0" ONE_ERROR_LINE)

# The paper's bed discs at 1 m/s. Reference integration (theory::viscoelastic_collision):
# pair e = 0.995649, t = 1.27524e-3 s, d_max = 4.32836e-4 m; wall e = 0.996211, t = 1.46500e-3 s.
restitution_case("default pair collision" "" 0
  STDOUT "^e=0\\.99564[89][0-9]*\ncontact_time=0\\.0012752[0-9]*\nmax_overlap=0\\.00043283[0-9]*\n$")
restitution_case("wall collision" "--wall" 0
  STDOUT "^e=0\\.99621[01][0-9]*\ncontact_time=0\\.0014650[0-9]*\nmax_overlap=0\\.00049730[0-9]*\n$")
# Elastic limit: e = 1 to Gear's error (4e-9 at dt = t_c / 2000).
restitution_case("elastic collision" "--damping-time|0" 0 STDOUT "^e=(1|1\\.00000000[0-9]*|0\\.99999999[0-9]*)\n")

foreach(extra IN ITEMS "" "--wall" "--velocity|4|--diameter2|0.012|--density2|1000")
  string(REPLACE "|" " " label "${extra}")
  add_test(NAME "restitution cli: --target-e 0.8 round trip ${label}"
    COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} -DTARGET=0.8 "-DEXTRA=${extra}" -P ${CMAKE_CURRENT_SOURCE_DIR}/round_trip.cmake)
endforeach()
