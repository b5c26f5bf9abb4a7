# The Python package's tests (pytest, docs/python.md "Tests"): one ctest entry per test file, run
# by Debian's interpreter from the checkout's root with the build's package on PYTHONPATH.
if(TARGET pinnpc_python)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PINNPC_SHARED_DIR=${PINNPC_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
