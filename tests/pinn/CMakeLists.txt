pinnpc_add_test(test_pinn
  SOURCES test_h5.cpp test_model_file.cpp test_pinn_model.cpp
  LIBS pinnpc_pinn HDF5::HDF5 pinnpc_test_support)
if(TARGET pinnpc_trainer)
  # The trainer's tests include torch (pinn/torch_pinn.hpp): a binary of their own.
  find_package(Torch REQUIRED)
  pinnpc_add_test(test_pinn_trainer SOURCES test_trainer.cpp test_train_run.cpp LIBS pinnpc_trainer torch)
  target_compile_options(test_pinn_trainer PRIVATE ${TORCH_CXX_FLAGS})
  # train | eval-model from the command line: errors, and a tiny datagen → train → eval run.
  add_test(NAME cli.train COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_train_cli.sh $<TARGET_FILE:pinnpc_cli>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.train PROPERTIES TIMEOUT 300)
endif()
# The dataset: layout, pairs, split, progress (the generator end to end is datagen's: tests/experiments).
pinnpc_add_test(test_dataset SOURCES test_dataset.cpp test_dataset_progress.cpp LIBS pinnpc_pinn HDF5::HDF5)
add_test(NAME cli.dataset COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_dataset_cli.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.dataset PROPERTIES TIMEOUT 300)
