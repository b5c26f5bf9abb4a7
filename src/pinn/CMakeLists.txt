# pinnpc_pinn: HDF5 file layer, datasets, the model file and PinnModel inference (Eigen
# only, no libtorch).
add_library(pinnpc_pinn STATIC h5.cpp model_file.cpp pinn_model.cpp evaluation.cpp)
target_link_libraries(pinnpc_pinn PUBLIC pinnpc_common pinnpc_dynamics PRIVATE HDF5::HDF5)
# The training dataset: layout writer/reader, training pairs, split (docs/data.md).
target_sources(pinnpc_pinn PRIVATE dataset.cpp)

# pinnpc_trainer: the libtorch trainer — the only target that links torch. Its public
# header (trainer.hpp) does not include torch; torch_pinn.hpp and trainer_internal.hpp are private to
# it (torch_pinn.hpp also to its tests); trainer_settings.cpp, train_run.cpp and eval_run.cpp
# (the eval-model run) include no torch.
if(PINNPC_BUILD_TRAINER)
  find_package(Torch REQUIRED)
  add_library(pinnpc_trainer STATIC
    trainer.cpp trainer_settings.cpp trainer_losses.cpp trainer_adam.cpp trainer_lbfgs.cpp trainer_selection.cpp
    torch_pinn.cpp train_run.cpp eval_run.cpp)
  target_link_libraries(pinnpc_trainer PUBLIC pinnpc_pinn PRIVATE torch)
  target_compile_options(pinnpc_trainer PRIVATE ${TORCH_CXX_FLAGS})  # torch's C++ ABI flags
endif()
