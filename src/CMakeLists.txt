# One static library per module; dependencies follow docs/design.md's module table.
set(PINNPC_MODULES common dynamics qp sim locomotion ident pinn mpc control closed_loop experiments)
foreach(m ${PINNPC_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
