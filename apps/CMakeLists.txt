# The pinnpc CLI: main in pinnpc.cpp, one file per command group (cmd_*.cpp), each defining
# `void add_<group>_commands(CLI::App&)` declared in commands.hpp.
#
# Two executables: `pinnpc`, which does not link libtorch, and `pinnpc-train` beside it (the
# same main with cmd_train.cpp: `train` and `eval-model`, linked with the trainer and libtorch).
# pinnpc's `train` and `eval-model` exec pinnpc-train with the same arguments
# (train_forward.cpp): loading libtorch costs about a second per process, which every other
# command and every child run of a campaign would pay otherwise (docs/design.md).
file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
list(REMOVE_ITEM cmd_sources ${CMAKE_CURRENT_SOURCE_DIR}/cmd_train.cpp)
set(cli_libs)
foreach(m experiments control mpc pinn ident locomotion sim qp dynamics common)
  list(APPEND cli_libs pinnpc_${m})
endforeach()

add_executable(pinnpc_cli pinnpc.cpp train_forward.cpp ${cmd_sources})
set_target_properties(pinnpc_cli PROPERTIES OUTPUT_NAME pinnpc RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(pinnpc_cli PRIVATE ${cli_libs} CLI11::CLI11)
target_include_directories(pinnpc_cli PRIVATE ${CMAKE_SOURCE_DIR})
# Where `pinnpc reproduce` finds the checkout's files (the report script, campaign files, the
# shipped model) when they are not under the working directory.
target_compile_definitions(pinnpc_cli PRIVATE PINNPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(TARGET pinnpc_trainer)  # PINNPC_BUILD_TRAINER=OFF: no train | eval-model commands
  target_compile_definitions(pinnpc_cli PRIVATE PINNPC_HAVE_TRAINER=1)
  add_executable(pinnpc_train_cli pinnpc.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cmd_train.cpp)
  set_target_properties(pinnpc_train_cli PROPERTIES OUTPUT_NAME pinnpc-train RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_link_libraries(pinnpc_train_cli PRIVATE pinnpc_trainer ${cli_libs} CLI11::CLI11)
  target_include_directories(pinnpc_train_cli PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(pinnpc_train_cli PRIVATE PINNPC_TRAINER_BINARY=1 PINNPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(pinnpc_cli pinnpc_train_cli)  # building pinnpc builds the binary it execs
endif()
