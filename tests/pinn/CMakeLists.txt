pinnpc_add_test(test_pinn SOURCES test_h5.cpp LIBS pinnpc_pinn)
# The dataset: layout, pairs, split, progress (fast).
pinnpc_add_test(test_dataset SOURCES test_dataset.cpp test_dataset_progress.cpp LIBS pinnpc_pinn HDF5::HDF5)
