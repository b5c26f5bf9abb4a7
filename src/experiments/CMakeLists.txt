add_library(pinnpc_experiments STATIC scenario.cpp metrics.cpp)
target_link_libraries(pinnpc_experiments PUBLIC pinnpc_common)
