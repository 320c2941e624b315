cmake_minimum_required(VERSION 3.25)
project(shaker VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SHAKER_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(SHAKER_MPI "Spread independent sweeps over MPI ranks when MPI is found" ON)
option(SHAKER_OPENMP "One soft-sphere run on several threads (OpenMP)" ON)
option(SHAKER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHAKER_PYTHON "Build the Python module (pybind11, for Debian's /usr/bin/python3)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(Catch2 2 REQUIRED)
if(SHAKER_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
endif()
if(SHAKER_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    message(STATUS "shaker: MPI ${MPI_CXX_VERSION} found; sweeps run under mpirun")
  else()
    message(STATUS "shaker: MPI not found (Debian: libopenmpi-dev openmpi-bin); building without it")
  endif()
endif()

add_compile_options(-Wall -Wextra)
# sqrt need not set errno; lets the compiler keep it inline (results are unchanged).
add_compile_options(-fno-math-errno)
# Floating-point operations are taken not to trap (IEEE non-stop arithmetic, which shaker never changes), so the
# compiler may compute both sides of a select: without it GCC 12 keeps the plate law's guarded division as a
# branch and leaves the drift loop scalar. Results are unchanged (no operation is reordered or contracted).
add_compile_options(-fno-trapping-math)
# '#pragma omp simd' on the hot particle loops (no OpenMP runtime).
add_compile_options(-fopenmp-simd)
# No fused multiply-add contraction: a loop's vector body and its scalar remainder then round alike, which is
# what makes a threaded soft-sphere run bit-identical to the serial one (threads split the loops elsewhere).
option(SHAKER_EXACT_THREADS "No FMA contraction, so thread counts give bit-identical soft-sphere runs" ON)
if(SHAKER_EXACT_THREADS)
  add_compile_options(-ffp-contract=off)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 false positives: -Wmaybe-uninitialized inside its own avx512fintrin.h when inlining Eigen, and
  # -Wrestrict inside std::string concatenation at -O3 (GCC bugs 105329, 105651).
  add_compile_options(-Wno-maybe-uninitialized -Wno-restrict)
endif()
if(SHAKER_NATIVE AND NOT SHAKER_SANITIZE)
  add_compile_options(-march=native)
endif()
if(SHAKER_SANITIZE)
  # SHAKER_CHECKS: the debug-build invariant checks (event-driven consistency after every advance) run too.
  add_compile_definitions(SHAKER_CHECKS)
  # Eigen picks its allocator by __SANITIZE_ADDRESS__; instrumented and plain files share Eigen arrays, so
  # every file is told the same (otherwise an array allocated in one is freed wrongly in the other).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=0)
  add_link_options(-fsanitize=address,undefined)
endif()
# The sanitizers instrument shaker's own code (its libraries, the command and the in-process tests), not
# Catch2's main or the tests that only drive the shaker process: those find nothing and cost build time.
function(shaker_instrument target)
  if(SHAKER_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
  endif()
endfunction()

# ccache when it is installed (a rebuild after a branch switch or a fresh clone of the same tree is then
# mostly cache hits); never required.
find_program(SHAKER_CCACHE ccache)
if(SHAKER_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SHAKER_CCACHE})
endif()

# The git revision goes into every summary.json and checkpoint: read at every build, not at configure time
# (a configure-time revision went stale after the next commit).
set(SHAKER_REVISION_HEADER ${PROJECT_BINARY_DIR}/generated/shaker_revision.hpp)
add_custom_target(shaker_revision ALL
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${SHAKER_REVISION_HEADER}
                          -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
                  BYPRODUCTS ${SHAKER_REVISION_HEADER})

# The Python module links the static libraries into a shared object: they are built position-independent.
# Not under the sanitizers (python3 would need their runtime preloaded).
set(SHAKER_BUILD_PYTHON OFF)
if(SHAKER_PYTHON AND NOT SHAKER_SANITIZE)
  # Debian's interpreter, where python3-numpy installs, not whichever python3 comes first on the PATH.
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(SHAKER_BUILD_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "shaker: Python module for ${Python_EXECUTABLE}")
  else()
    message(STATUS "shaker: Python headers or pybind11 not found (Debian: python3-dev, pybind11-dev); building "
                   "without the Python module")
  endif()
endif()

enable_testing()
add_subdirectory(core)
add_subdirectory(softsphere)
add_subdirectory(eventdriven)
add_subdirectory(apps)
# The benchmarks are not in the default build: `cmake --build --preset release --target benchmarks`, or
# SHAKER_BENCHMARKS=ON. Their smoke runs are the CTest label bench (ctest --preset bench).
option(SHAKER_BENCHMARKS "Build the benchmarks with the default target" OFF)
if(SHAKER_BENCHMARKS)
  add_subdirectory(bench)
else()
  add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()
if(SHAKER_BUILD_PYTHON)
  add_subdirectory(python)
endif()

add_subdirectory(tests)
include(cmake/install.cmake)
