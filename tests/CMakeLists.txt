# Two test executables on one Catch2 main:
#   shaker_tests      the in-process tests (physics, readers, rules, the event calendar): built like the code
#                     they test, and instrumented under the sanitizers;
#   shaker_cli_tests  the tests that drive the shaker command as a process and read what it writes: -O1, not
#                     instrumented (under the sanitizers the shaker process they drive is).
# Every test case is a CTest test.
include(Catch)

# Catch2's runner, compiled once, unoptimised (it is most of the suite's build time at -O3 and never changes).
add_library(shaker_catch_main OBJECT main.cpp)
target_link_libraries(shaker_catch_main PRIVATE Catch2::Catch2)
target_compile_options(shaker_catch_main PRIVATE -O0 -g0)

set(in_process_tests
  test_scene.cpp test_cluster_observer.cpp test_drive.cpp test_initial_state.cpp test_xyz_io.cpp test_observers.cpp test_run.cpp
  test_spring_dashpot.cpp test_hertz_law.cpp test_hertz_soft.cpp test_ed_hertz.cpp test_directory_lock.cpp test_soft_collisions.cpp test_soft_hard_cases.cpp test_ed_rules.cpp
  test_ed_dynamics.cpp test_sweep.cpp test_fuzz.cpp test_soft_threads.cpp test_soft_precision.cpp
  test_contact_force.cpp test_coulomb_friction.cpp test_collapse_remedies.cpp test_warm_start.cpp
  test_layer_observables.cpp test_contact_order.cpp test_time_averages.cpp test_ed_parameters.cpp test_ed_energy.cpp test_soft_energy.cpp
  test_event_calendar.cpp test_number_format.cpp test_transition_markers.cpp)
set(process_tests test_cli.cpp test_cli_paths.cpp test_cli_sweep.cpp test_resume.cpp test_resume_signals.cpp test_resume_sweep.cpp test_golden.cpp test_scale.cpp test_bulk_regression.cpp)

add_executable(shaker_tests ${in_process_tests} $<TARGET_OBJECTS:shaker_catch_main>)
target_link_libraries(shaker_tests PRIVATE shaker_commands Catch2::Catch2)
target_precompile_headers(shaker_tests PRIVATE <catch2/catch.hpp> <Eigen/Core> <gsl/gsl_rng.h> <cmath> <string>
                          <vector>)
shaker_instrument(shaker_tests)

add_executable(shaker_cli_tests ${process_tests} $<TARGET_OBJECTS:shaker_catch_main>)
target_link_libraries(shaker_cli_tests PRIVATE shaker_core Catch2::Catch2)
target_compile_options(shaker_cli_tests PRIVATE -O1)
target_precompile_headers(shaker_cli_tests PRIVATE <catch2/catch.hpp> <nlohmann/json.hpp> <string> <vector>)

foreach(target shaker_tests shaker_cli_tests)
  target_compile_definitions(${target} PRIVATE SHAKER_BINARY="$<TARGET_FILE:shaker>"
                                               SHAKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} shaker)
endforeach()
if(SHAKER_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(shaker_cli_tests PRIVATE SHAKER_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
if(SHAKER_OPENMP AND OpenMP_CXX_FOUND)
  target_compile_definitions(shaker_tests PRIVATE SHAKER_TEST_OPENMP)
endif()
# Under the sanitizers (5-10 times slower) a few long cases run shorter versions of themselves
# (test::kSanitized in tests/helpers.hpp), with the same assertions.
if(SHAKER_SANITIZE)
  target_compile_definitions(shaker_tests PRIVATE SHAKER_TEST_SANITIZED)
  target_compile_definitions(shaker_cli_tests PRIVATE SHAKER_TEST_SANITIZED)
endif()

# Which cases each build runs.
# - Release: everything but [slow] (the labelled slow suite, ctest --preset slow).
# - Sanitizers: the in-process cases but the [long] ones (long runs checked for their numbers, whose code paths
#   shorter cases take), and of the process-driving cases those where a memory or undefined-behaviour error
#   would hide: [resume] (kill -9 and resume, signals, damaged checkpoints, a full disk) and [threads] (sweeps on
#   two threads).
# --warn NoTests: a CTest test whose filter matches no case (a name CMake cut at a ";") fails instead of
# passing with nothing run.
if(SHAKER_SANITIZE)
  set(spec_shaker_tests "~[slow]~[long]")
  set(spec_shaker_cli_tests "~[slow]~[long][resume],~[slow]~[long][threads]")
else()
  set(spec_shaker_tests "~[slow]")
  set(spec_shaker_cli_tests "~[slow]")
endif()
# Cases tagged [two_cores] run two threads or processes: they reserve both processors, so that ctest -j2 does
# not run a second case beside them on the project's 2-core machine.
foreach(target shaker_tests shaker_cli_tests)
  set(one_core "")
  set(two_cores "")
  string(REPLACE "," ";" alternatives "${spec_${target}}")
  foreach(alternative ${alternatives})
    list(APPEND one_core "${alternative}~[two_cores]")
    list(APPEND two_cores "${alternative}[two_cores]")
  endforeach()
  string(REPLACE ";" "," one_core "${one_core}")
  string(REPLACE ";" "," two_cores "${two_cores}")
  catch_discover_tests(${target} TEST_SPEC "${one_core}" EXTRA_ARGS --warn NoTests)
  catch_discover_tests(${target} TEST_SPEC "${two_cores}" EXTRA_ARGS --warn NoTests PROPERTIES PROCESSORS 2)
endforeach()
# Discovered only while some case carries the tag: Catch warns of an empty discovery at every build.
file(GLOB test_sources "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
set(slow_cases "")
foreach(source ${test_sources})
  file(STRINGS "${source}" tagged REGEX "TEST_CASE\\(.*\\[slow\\]")
  list(APPEND slow_cases ${tagged})
endforeach()
if(slow_cases)
  catch_discover_tests(shaker_tests TEST_SPEC "[slow]" TEST_PREFIX "slow:" EXTRA_ARGS --warn NoTests PROPERTIES LABELS slow)
endif()

# The rooms guard: no source file past 450 lines or function past 80 beyond tests/room_limits.txt, no include
# that docs/ARCHITECTURE.md forbids; and its self-test, that each of those checks fails on a tree that breaks it.
if(NOT SHAKER_SANITIZE)
  add_test(NAME rooms COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-rooms)
  # docs/KEYS.md's table is what `shaker keys --markdown` prints: the key table is its only source.
  add_test(NAME keys_table_in_docs COMMAND bash -c
           "sed -n '/^| key |/,$p' '${PROJECT_SOURCE_DIR}/docs/KEYS.md' | diff - <('$<TARGET_FILE:shaker>' keys --markdown)")
  add_test(NAME rooms_self_test COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-rooms --self-test)
  # Numbers the docs quote from the reproduction's data (docs/quoted_numbers.tsv), against their sources.
  add_test(NAME quoted_numbers COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-quoted-numbers)
  add_test(NAME quoted_numbers_self_test COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-quoted-numbers --self-test)
  # The planted bugs still apply to the code (each find text once), so the mutation score keeps measuring it.
  add_test(NAME mutation_list COMMAND ${PROJECT_SOURCE_DIR}/scripts/mutation-test --check)
  add_test(NAME sanitizer_plant_list COMMAND ${PROJECT_SOURCE_DIR}/scripts/mutation-test --check --list
                                             ${PROJECT_SOURCE_DIR}/tests/sanitizer_plants.txt)
endif()

# The Python module's tests (pytest), with the release suite: the module is not built under the sanitizers.
if(SHAKER_BUILD_PYTHON)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SHAKER_BINARY=$<TARGET_FILE:shaker>;PYTHONDONTWRITEBYTECODE=1")
  # cmake --install into a temporary prefix, then the installed binary and module from elsewhere.
  add_test(NAME install_tree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install ${PROJECT_BINARY_DIR})
endif()

# The longest cases start first: CTest orders by COST, which tests/schedule.tsv gives from a measured run
# (scripts/test-schedule writes it). A fresh clone has no cost history of its own, and CTest's own history
# cannot hold names with spaces. Names the file does not know start after those it does.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/schedule.cmake)
