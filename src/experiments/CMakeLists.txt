add_library(pinnpc_experiments STATIC scenario.cpp metrics.cpp runner.cpp controller_factory.cpp)
target_link_libraries(pinnpc_experiments PUBLIC pinnpc_common pinnpc_sim pinnpc_control)
