pinnpc_add_test(test_common SOURCES test_rotation.cpp test_yaml_util.cpp test_file_util.cpp LIBS pinnpc_common)
