# network: the libtorch side, one static library per subject folder (docs/design.md, Layout). It uses
# the geometry core and mesh only, never CGAL or PCL headers, so TSTN_NETWORK_ONLY builds it with
# Eigen and libtorch alone (for the CUDA libtorch of a PyTorch wheel).

# The modules (E_s, E_t, G, D), the losses, tensor conversion, devices, the CPU runtime, FLOP counts
# and checkpoints.
tstn_module(tstn_network_model ALIAS tstn::network_model SUBJECT model SOURCES
  checkpoint.cpp checkpoint_info.cpp checkpoint_records.cpp device.cpp flops.cpp losses.cpp modules.cpp options.cpp runtime.cpp skinning.cpp
  skinning_rig.cpp source_rest.cpp tensor_convert.cpp)
target_link_libraries(tstn_network_model PUBLIC tstn::geometry_mesh torch PRIVATE ${CMAKE_DL_LIBS})
if(TSTN_SANITIZE)
  return()  # the sanitized build needs the model library alone, for the checkpoint loader's fuzz target
endif()

# Inference over sequences of any length, with blended windows.
tstn_module(tstn_network_inference ALIAS tstn::network_inference SUBJECT inference SOURCES inference.cpp)
target_link_libraries(tstn_network_inference PUBLIC tstn::network_model)

# Training: examples and the trainer.
tstn_module(tstn_network_training ALIAS tstn::network_training SUBJECT training SOURCES
  trainer.cpp training_examples.cpp)
target_link_libraries(tstn_network_training PUBLIC tstn::network_model)

# Data-parallel training over c10d's Gloo process group. It needs Gloo's headers (Debian:
# libgloo-dev; a PyTorch wheel bundles them) and the flags libtorch was built with. The full build
# requires them; a network-only build leaves this target out when they are missing.
find_path(TSTN_GLOO_INCLUDE_DIR gloo/config.h HINTS ${TORCH_INCLUDE_DIRS})
if(TSTN_GLOO_INCLUDE_DIR)
  tstn_module(tstn_network_distributed ALIAS tstn::network_distributed SUBJECT distributed SOURCES distributed.cpp)
  target_link_libraries(tstn_network_distributed PUBLIC tstn::network_training)
  target_compile_definitions(tstn_network_distributed PRIVATE USE_C10D_GLOO USE_DISTRIBUTED)
elseif(NOT TSTN_NETWORK_ONLY)
  message(FATAL_ERROR "tstn: no gloo/config.h found: install libgloo-dev (scripts/setup.sh does)")
else()
  message(STATUS "tstn: no gloo/config.h found: tstn_network_distributed is left out")
endif()

if(TSTN_NETWORK_ONLY)
  return()
endif()

# Training examples read from a dataset folder.
tstn_module(tstn_network_dataset ALIAS tstn::network_dataset SUBJECT dataset SOURCES body_rig.cpp dataset_examples.cpp)
target_link_libraries(tstn_network_dataset PUBLIC tstn::network_training tstn::geometry_dataset)

# A training session around the trainer: resume, the JSONL log, checkpoint cadence, the leader rank.
tstn_module(tstn_network_session ALIAS tstn::network_session SUBJECT session SOURCES training_session.cpp)
target_link_libraries(tstn_network_session PUBLIC tstn::network_training
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
