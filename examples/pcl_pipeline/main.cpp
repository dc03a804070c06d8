// pcl_pipeline METHOD IDENTITY SOURCE_REST MOTION OUT_DIR
//
// Loads the meshes (tstn's readers: .obj, .ply, .off; MOTION a folder, pattern or list) into
// pcl::PolygonMesh, as a PCL pipeline would hold them, runs tstn::pcl::ShapeTransfer in PCL's
// setInput.../compute style, and writes each result frame as PLY. Exit 0 on success, 1 on failure.
#include <filesystem>
#include <iostream>

#include <pcl/PolygonMesh.h>

#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/pcl/polygon_mesh.h"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: pcl_pipeline METHOD IDENTITY SOURCE_REST MOTION OUT_DIR\n";
    return 2;
  }
  try {
    auto load = [](const std::string& path) {
      return pcl::PolygonMesh::ConstPtr(new pcl::PolygonMesh(tstn::pcl::to_polygon_mesh(tstn::geometry::read_mesh(path))));
    };
    const tstn::geometry::MeshSequence sequence = tstn::geometry::read_sequence(argv[4]);
    std::vector<pcl::PolygonMesh::ConstPtr> motion;
    for (Eigen::Index t = 0; t < sequence.num_frames(); ++t) {
      motion.emplace_back(new pcl::PolygonMesh(tstn::pcl::to_polygon_mesh(sequence.frame(t))));
    }

    tstn::pcl::ShapeTransfer::Ptr transfer(new tstn::pcl::ShapeTransfer(argv[1]));
    transfer->setInputIdentity(load(argv[2]));
    transfer->setInputMotion(motion);
    if (transfer->getMethod().needs_source_rest()) transfer->setSourceRest(load(argv[3]));
    std::vector<pcl::PolygonMesh> result;
    transfer->compute(result);

    std::filesystem::create_directories(argv[5]);
    for (std::size_t t = 0; t < result.size(); ++t) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04zu.ply", t);
      tstn::geometry::write_mesh(std::filesystem::path(argv[5]) / name, tstn::pcl::to_mesh(result[t]));
    }
    std::cout << argv[1] << ": wrote " << result.size() << " PLY frames to " << argv[5] << " in "
              << transfer->getTimings().total_seconds << " s\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pcl_pipeline: " << e.what() << "\n";
    return 1;
  }
}
