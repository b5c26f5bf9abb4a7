# pinnpc_pinn: HDF5 file layer, datasets, PinnModel inference (Eigen only, no libtorch).
add_library(pinnpc_pinn STATIC h5.cpp)
target_link_libraries(pinnpc_pinn PUBLIC pinnpc_common PRIVATE HDF5::HDF5)
# The training dataset: layout writer/reader, training pairs, split (docs/data.md).
target_sources(pinnpc_pinn PRIVATE dataset.cpp)
