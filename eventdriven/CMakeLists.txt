add_library(shaker_eventdriven collision_rules.cpp ed_backend.cpp ed_checkpoint.cpp ed_collisions.cpp ed_energy.cpp ed_prediction.cpp ed_remedies.cpp ed_sampling.cpp ed_watchdogs.cpp event_calendar.cpp overlap_projection.cpp
                               plate_prediction.cpp speed_restitution.cpp)
target_link_libraries(shaker_eventdriven PUBLIC shaker_core)
shaker_instrument(shaker_eventdriven)
