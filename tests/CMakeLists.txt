# pinnpc_add_test(NAME module SOURCES... LIBS...) — one GoogleTest executable per test file group.
function(pinnpc_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PINNPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PINNPC_SHARED_DIR="${PINNPC_SHARED_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  # DISCOVERY_TIMEOUT: a libtorch test binary takes seconds to start on a loaded machine.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

# Shared helpers first: the module tests link them.
add_subdirectory(support)

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT d STREQUAL ${CMAKE_CURRENT_SOURCE_DIR}/support)
    add_subdirectory(${d})
  endif()
endforeach()

# No function in src/ or apps/ longer than 80 lines (scripts/long_functions.py; README "Function length").
add_test(NAME long_functions COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/long_functions.py --max 80
         ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/apps)
