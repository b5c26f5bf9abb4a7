# One run: scenario file → controller (registry, factory) → loop → metrics (pinnpc sim, pinnpc identify).
add_library(pinnpc_scenario STATIC scenario.cpp realism_config.cpp metrics.cpp runner.cpp controller_registry.cpp
                                   controller_factory.cpp identify.cpp setup.cpp)
target_link_libraries(pinnpc_scenario PUBLIC pinnpc_closed_loop pinnpc_common pinnpc_sim pinnpc_control pinnpc_mpc pinnpc_locomotion
                                             pinnpc_ident pinnpc_dynamics)
