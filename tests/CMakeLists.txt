add_executable(shaker_tests
  main.cpp test_scene.cpp test_drive.cpp test_initial_state.cpp test_xyz_io.cpp test_observers.cpp
  test_run.cpp test_spring_dashpot.cpp test_soft_collisions.cpp test_soft_hard_cases.cpp test_cli.cpp
  test_ed_rules.cpp test_ed_dynamics.cpp test_sweep.cpp test_resume.cpp test_fuzz.cpp test_scale.cpp test_soft_threads.cpp test_soft_precision.cpp
  test_golden.cpp test_contact_force.cpp test_coulomb_friction.cpp test_collapse_remedies.cpp test_warm_start.cpp test_layer_observables.cpp
  test_contact_order.cpp test_time_averages.cpp test_ed_parameters.cpp test_bulk_regression.cpp
  test_event_calendar.cpp test_number_format.cpp)
target_link_libraries(shaker_tests PRIVATE shaker_commands Catch2::Catch2)
target_compile_definitions(shaker_tests PRIVATE SHAKER_BINARY="$<TARGET_FILE:shaker>"
                                                SHAKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SHAKER_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(shaker_tests PRIVATE SHAKER_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
if(SHAKER_OPENMP AND OpenMP_CXX_FOUND)
  target_compile_definitions(shaker_tests PRIVATE SHAKER_TEST_OPENMP)
endif()
# Under the sanitizers (5-10 times slower) a few long cases run shorter versions of themselves
# (test::kSanitized in tests/helpers.hpp), with the same assertions.
if(SHAKER_SANITIZE)
  target_compile_definitions(shaker_tests PRIVATE SHAKER_TEST_SANITIZED)
endif()
add_dependencies(shaker_tests shaker)
include(Catch)
# Every test case is a CTest test. Cases tagged [slow] form the labelled slow suite (README: ctest -L slow).
# --warn NoTests: a CTest test whose filter matches no case (a name CMake cut at a ";") fails instead of
# passing with nothing run.
# Cases tagged [long] are long runs checked for their numbers, whose code paths shorter cases also take (the
# bulk regressions, the golden reproduce --quick): the release suite runs them, the sanitizer suite, 5-10 times
# slower, does not.
if(SHAKER_SANITIZE)
  set(default_spec "~[slow]~[long]")
else()
  set(default_spec "~[slow]")
endif()
catch_discover_tests(shaker_tests TEST_SPEC "${default_spec}" EXTRA_ARGS --warn NoTests)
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

# The Python module's tests (pytest), with the release suite: the module is not built under the sanitizers.
if(SHAKER_BUILD_PYTHON)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SHAKER_BINARY=$<TARGET_FILE:shaker>;PYTHONDONTWRITEBYTECODE=1")
endif()
