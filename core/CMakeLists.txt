add_library(shaker_core
  atomic_file.cpp build_info.cpp cell_grid.cpp directory_lock.cpp drive.cpp drive_envelope.cpp drive_protocols.cpp fit.cpp initial_state.cpp json_records.cpp cluster_observer.cpp layer_observer.cpp layer_summary.cpp live_file.cpp memory_budget.cpp number_format.cpp observers.cpp sweep.cpp progress.cpp run.cpp run_checkpoint.cpp run_fields.cpp run_outputs.cpp sample_watchdog.cpp
  phase_profile.cpp scene.cpp scene_keys.cpp scene_warnings.cpp
  hertz_law.cpp spring_dashpot.cpp transition_markers.cpp xyz_io.cpp)
target_include_directories(shaker_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shaker_core PUBLIC Eigen3::Eigen GSL::gsl Boost::program_options nlohmann_json::nlohmann_json)
target_compile_definitions(shaker_core PRIVATE SHAKER_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_include_directories(shaker_core PRIVATE ${PROJECT_BINARY_DIR}/generated)
add_dependencies(shaker_core shaker_revision)
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS "SHAKER_VERSION=\"${PROJECT_VERSION}\"")
shaker_instrument(shaker_core)
