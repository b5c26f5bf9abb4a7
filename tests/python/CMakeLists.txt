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
  # The examples run too, so that they cannot rot (examples/python, docs/python.md "Tutorials").
  set(py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  add_test(NAME python.example.own_network
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/python/own_network.py --out ${CMAKE_CURRENT_BINARY_DIR}/own_network
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME python.example.residual_cmpc
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/python/residual_cmpc.py WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python.example.own_network python.example.residual_cmpc PROPERTIES
    TIMEOUT 300 LABELS python ENVIRONMENT "${py_env}")
  if(EXISTS ${PINNPC_SHARED_DIR}/qp-problems/mpc/QUADMPC0.QPS)
    add_test(NAME python.example.qp_interface
      COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/python/qp_interface.py --shared ${PINNPC_SHARED_DIR}
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python.example.qp_interface PROPERTIES TIMEOUT 120 LABELS python ENVIRONMENT "${py_env}")
  endif()
endif()
