# shaker_runtime: what drivers other than the CLI need (the backend registry, sweep jobs over threads and
# MPI ranks); tests and benches link this. shaker_commands: the subcommands, one file each.
find_package(Threads REQUIRED)
add_library(shaker_runtime backend_registry.cpp sweep_jobs.cpp world.cpp)
target_include_directories(shaker_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shaker_runtime PUBLIC shaker_core shaker_softsphere shaker_eventdriven Threads::Threads)
if(SHAKER_MPI AND MPI_CXX_FOUND)
  target_compile_definitions(shaker_runtime PRIVATE SHAKER_MPI)
  target_link_libraries(shaker_runtime PRIVATE MPI::MPI_CXX)
endif()
add_library(shaker_commands cli_options.cpp command_compare.cpp command_init.cpp command_laws.cpp figure_templates.cpp phase_grid.cpp reproduce_claims.cpp
                            command_run.cpp command_sweep.cpp phase_diagram.cpp reproduce.cpp)
target_link_libraries(shaker_commands PUBLIC shaker_runtime)
target_compile_definitions(shaker_commands PRIVATE SHAKER_FIGURES_DIR="${PROJECT_SOURCE_DIR}/scripts/figures")
add_executable(shaker shaker.cpp)
target_link_libraries(shaker PRIVATE shaker_commands)
set_target_properties(shaker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
