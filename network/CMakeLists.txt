# libtorch modules and everything that runs them. Uses the geometry core types only: no CGAL or PCL
# headers, so that this module builds with nothing but Eigen and libtorch.
tstn_module(tstn_network ALIAS tstn::network SOURCES
  src/device.cpp
  src/examples.cpp
  src/flops.cpp
  src/inference.cpp
  src/losses.cpp
  src/modules.cpp
  src/options.cpp
  src/runtime.cpp
  src/tensor_convert.cpp
  src/trainer.cpp
)
target_link_libraries(tstn_network PUBLIC tstn::geometry torch PRIVATE ${CMAKE_DL_LIBS})
# Examples from dataset folders need the dataset reader, which is not part of the Eigen-only core.
if(NOT TSTN_NETWORK_ONLY)
  target_sources(tstn_network PRIVATE src/dataset_examples.cpp)
endif()

# c10d's Gloo process group needs Gloo's headers (Debian: libgloo-dev; a PyTorch wheel bundles them)
# and the flags libtorch was built with. Without them the build still works and data-parallel
# training says why it is unavailable.
find_path(TSTN_GLOO_INCLUDE_DIR gloo/config.h HINTS ${TORCH_INCLUDE_DIRS})
if(TSTN_GLOO_INCLUDE_DIR)
  target_sources(tstn_network PRIVATE src/distributed.cpp)
  set_source_files_properties(src/distributed.cpp PROPERTIES COMPILE_DEFINITIONS "USE_C10D_GLOO;USE_DISTRIBUTED")
else()
  message(WARNING "tstn: no gloo/config.h found: data-parallel training is left out (install libgloo-dev)")
  target_sources(tstn_network PRIVATE src/distributed_unavailable.cpp)
endif()
