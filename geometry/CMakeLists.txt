# geometry: one static library per subject folder (docs/design.md, Layout). Dependencies point one
# way, core <- mesh <- io <- bodies <- motion <- dataset, and baselines on bodies. core and mesh need
# nothing but Eigen, so that TSTN_NETWORK_ONLY builds the network with Eigen and libtorch alone.

# Errors, logging, atomic writes, seeded RNG, the version: std only.
tstn_module(tstn_geometry_core ALIAS tstn::geometry_core SUBJECT core SOURCES
  atomic_file.cpp error.cpp log.cpp read_file.cpp split.cpp version.cpp zip_directory.cpp)
target_link_libraries(tstn_geometry_core PUBLIC Threads::Threads)
target_compile_definitions(tstn_geometry_core PRIVATE TSTN_VERSION="${PROJECT_VERSION}")

# Mesh, MeshSequence and what is computed on them alone.
tstn_module(tstn_geometry_mesh ALIAS tstn::geometry_mesh SUBJECT mesh SOURCES
  bounding_box.cpp centroid.cpp closest_point_on_triangle.cpp edges.cpp kd_tree.cpp mesh_sequence.cpp
  normals.cpp primitives.cpp topology_report.cpp validate_mesh.cpp vertex_adjacency.cpp)
target_link_libraries(tstn_geometry_mesh PUBLIC tstn::geometry_core Eigen3::Eigen)

if(TSTN_NETWORK_ONLY)
  return()
endif()

# File formats: OBJ, PLY, OFF, PCD point clouds, sequences, NPY/NPZ.
tstn_module(tstn_geometry_io ALIAS tstn::geometry_io SUBJECT io SOURCES
  mesh_io.cpp npz.cpp npz_write.cpp obj_format.cpp off_format.cpp pcd_format.cpp ply_format.cpp read_gzip.cpp
  sequence_archives.cpp sequence_io.cpp stl_format.cpp)
target_link_libraries(tstn_geometry_io PUBLIC tstn::geometry_mesh PRIVATE ZLIB::ZLIB TinyGLTF::TinyGLTF)

# Skeletons, skinning, body models, decimation, soft tissue, contacts. CGAL stays in few
# translation units (cgal_mesh_ops.cpp, contacts.cpp) and out of the public headers.
tstn_module(tstn_geometry_bodies ALIAS tstn::geometry_bodies SUBJECT bodies SOURCES
  body_model.cpp cgal_mesh_ops.cpp contacts.cpp linear_blend_skinning.cpp load_body_model.cpp
  joint_regressor.cpp makehuman_body.cpp marching_tetrahedra.cpp procedural_body.cpp shape_basis.cpp skeleton.cpp smpl_body.cpp
  soft_tissue.cpp
  template_decimation.cpp)
target_link_libraries(tstn_geometry_bodies PUBLIC tstn::geometry_io
  PRIVATE CGAL::CGAL $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# Motions: Biovision files, AMASS, procedural clips, retargeting, posing a body.
tstn_module(tstn_geometry_motion ALIAS tstn::geometry_motion SUBJECT motion SOURCES
  amass.cpp biovision.cpp joint_map.cpp motion.cpp motion_source.cpp procedural_clips.cpp random_motion.cpp
  retarget.cpp)
target_link_libraries(tstn_geometry_motion PUBLIC tstn::geometry_bodies)

# Datasets: identities x motions on disk, with a manifest.
tstn_module(tstn_geometry_dataset ALIAS tstn::geometry_dataset SUBJECT dataset SOURCES
  dataset.cpp dataset_reader.cpp)
target_link_libraries(tstn_geometry_dataset PUBLIC tstn::geometry_motion
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The optimisation baselines: deformation transfer and contact-preserving transfer.
tstn_module(tstn_geometry_baselines ALIAS tstn::geometry_baselines SUBJECT baselines SOURCES
  contact_preserving_transfer.cpp deformation_transfer.cpp)
target_link_libraries(tstn_geometry_baselines PUBLIC tstn::geometry_bodies)

# Fitting a body template to a scan of any topology: alignment, body-model fit, non-rigid ICP, report.
# CGAL's AABB tree is reached through bodies' internal cgal_mesh_ops.h, so no CGAL header here. It
# uses motion's skeleton anchors to find the arms of any body's skeleton.
tstn_module(tstn_geometry_fitting ALIAS tstn::geometry_fitting SUBJECT fitting SOURCES
  body_model_fit.cpp correspondences.cpp fit_report.cpp fit_template.cpp initial_alignment.cpp limb_search.cpp nonrigid_icp.cpp
  scan.cpp surface_search.cpp synthetic_scan.cpp)
target_link_libraries(tstn_geometry_fitting PUBLIC tstn::geometry_motion)
