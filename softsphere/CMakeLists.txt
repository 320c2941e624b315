add_library(shaker_softsphere collision_probe.cpp collision_reference.cpp soft_backend.cpp soft_checkpoint.cpp soft_engine.cpp soft_kernels.cpp soft_watchdog.cpp energy_audit.cpp thread_bands.cpp
                              verlet_list.cpp)
target_link_libraries(shaker_softsphere PUBLIC shaker_core)
if(SHAKER_OPENMP AND OpenMP_CXX_FOUND)
  target_link_libraries(shaker_softsphere PUBLIC OpenMP::OpenMP_CXX)
endif()
shaker_instrument(shaker_softsphere)
