# The one closed loop: simulator + controller, tick by tick, with the fall check
# (run_loop, FallCriteria). Below experiments, so that the controllers' and the identifier's
# closed-loop tests run it without the scenario layer.
add_library(pinnpc_closed_loop STATIC loop.cpp)
target_link_libraries(pinnpc_closed_loop PUBLIC pinnpc_common pinnpc_sim pinnpc_control)
