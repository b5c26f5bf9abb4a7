# The closed loop (src/closed_loop): the tick protocol, stop / step_and_stop, edited efforts, falls.
pinnpc_add_test(test_loop SOURCES test_loop.cpp LIBS pinnpc_closed_loop pinnpc_test_support)
