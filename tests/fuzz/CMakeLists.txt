# libFuzzer targets for every reader of untrusted files (TSTN_SANITIZE builds only), and the seed
# corpora of valid files they start from. scripts/fuzz.sh TARGET SECONDS runs one.
set(tstn_fuzz_targets obj ply off stl pcd biovision npy npz manifest checkpoint_info checkpoint_records checkpoint)

# The checkpoint metadata codec and the check of a checkpoint's records need no libtorch: their
# sources are built into their targets.
set(fuzz_obj_libs tstn::geometry_io)
set(fuzz_ply_libs tstn::geometry_io)
set(fuzz_off_libs tstn::geometry_io)
set(fuzz_stl_libs tstn::geometry_io)
set(fuzz_pcd_libs tstn::geometry_io)
set(fuzz_biovision_libs tstn::geometry_motion)
set(fuzz_npy_libs tstn::geometry_io)
set(fuzz_npz_libs tstn::geometry_io)
set(fuzz_manifest_libs tstn::geometry_dataset)
set(fuzz_checkpoint_info_libs tstn::geometry_core)
set(fuzz_checkpoint_records_libs tstn::geometry_core)
set(fuzz_checkpoint_records_sources ${PROJECT_SOURCE_DIR}/network/src/model/checkpoint_records.cpp)
# The whole checkpoint loader, libtorch's side included.
set(fuzz_checkpoint_libs tstn::network_model)
set(fuzz_checkpoint_info_sources
  ${PROJECT_SOURCE_DIR}/network/src/model/checkpoint_info.cpp ${PROJECT_SOURCE_DIR}/network/src/model/options.cpp)

foreach(target ${tstn_fuzz_targets})
  add_executable(fuzz_${target} fuzz_${target}.cpp ${fuzz_${target}_sources})
  target_link_libraries(fuzz_${target} PRIVATE ${fuzz_${target}_libs} tstn_warnings)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/network/include)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE tstn::geometry_dataset tstn_test_paths ZLIB::ZLIB GTest::gtest tstn_warnings)
target_include_directories(fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/network/include)
target_sources(fuzz_seeds PRIVATE ${fuzz_checkpoint_info_sources})

# The seeds of fuzz_checkpoint are small models that the network library itself writes.
add_executable(fuzz_checkpoint_seeds fuzz_checkpoint_seeds.cpp)
target_link_libraries(fuzz_checkpoint_seeds PRIVATE tstn::network_model tstn_warnings)
