# The pinnpc CLI: main in pinnpc.cpp, one file per command group (cmd_*.cpp), each defining
# `void add_<group>_commands(CLI::App&)` declared in commands.hpp.
file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
if(NOT TARGET pinnpc_trainer)  # PINNPC_BUILD_TRAINER=OFF: no train | eval-model commands
  list(REMOVE_ITEM cmd_sources ${CMAKE_CURRENT_SOURCE_DIR}/cmd_train.cpp)
endif()
add_executable(pinnpc_cli pinnpc.cpp ${cmd_sources})
set_target_properties(pinnpc_cli PROPERTIES OUTPUT_NAME pinnpc RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set(cli_libs)
foreach(m experiments control mpc trainer pinn ident locomotion sim qp dynamics common)
  if(TARGET pinnpc_${m})
    list(APPEND cli_libs pinnpc_${m})
  endif()
endforeach()
target_link_libraries(pinnpc_cli PRIVATE ${cli_libs} CLI11::CLI11)
target_include_directories(pinnpc_cli PRIVATE ${CMAKE_SOURCE_DIR})
# Where `pinnpc reproduce` finds the checkout's files (the report script, campaign files, the
# shipped model) when they are not under the working directory.
target_compile_definitions(pinnpc_cli PRIVATE PINNPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(TARGET pinnpc_trainer)
  target_compile_definitions(pinnpc_cli PRIVATE PINNPC_HAVE_TRAINER=1)
endif()
