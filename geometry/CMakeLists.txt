# Core types, mesh and sequence I/O and topology. This core needs only Eigen, so that the network
# can be built with nothing but Eigen and libtorch (TSTN_NETWORK_ONLY).
tstn_module(tstn_geometry ALIAS tstn::geometry SOURCES
  src/atomic_file.cpp
  src/bounding_box.cpp
  src/centroid.cpp
  src/closest_point_on_triangle.cpp
  src/deformation_transfer.cpp
  src/edges.cpp
  src/error.cpp
  src/kd_tree.cpp
  src/log.cpp
  src/mesh_io.cpp
  src/mesh_sequence.cpp
  src/normals.cpp
  src/obj_format.cpp
  src/off_format.cpp
  src/ply_format.cpp
  src/primitives.cpp
  src/read_file.cpp
  src/sequence_io.cpp
  src/topology_report.cpp
  src/validate_mesh.cpp
  src/vertex_adjacency.cpp
)
target_link_libraries(tstn_geometry PUBLIC Eigen3::Eigen Threads::Threads)

# Skeletons, skinning and the body models. The CGAL parts stay in few translation units
# (cgal_mesh_ops.cpp) and out of the public headers.
target_sources(tstn_geometry PRIVATE
  src/body_model.cpp
  src/bvh.cpp
  src/linear_blend_skinning.cpp
  src/motion.cpp
  src/motion_source.cpp
  src/procedural_clips.cpp
  src/retarget.cpp
  src/skeleton.cpp
)
if(NOT TSTN_NETWORK_ONLY)
  target_sources(tstn_geometry PRIVATE
    src/amass.cpp
    src/cgal_mesh_ops.cpp
    src/contact_preserving_transfer.cpp
    src/contacts.cpp
    src/marching_tetrahedra.cpp
    src/dataset.cpp
    src/dataset_reader.cpp
    src/load_body_model.cpp
    src/makehuman_body.cpp
    src/npz.cpp
    src/read_gzip.cpp
    src/smpl_body.cpp
    src/soft_tissue.cpp
    src/template_decimation.cpp
    src/procedural_body.cpp
  )
  target_link_libraries(tstn_geometry PRIVATE CGAL::CGAL $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> ZLIB::ZLIB)
endif()
