// cgal_pipeline METHOD IDENTITY.off SOURCE_REST.off MOTION_DIR TRUTH_DIR OUT_DIR
//
// Reads an identity scan and a motion (a folder of .off frames) as CGAL Surface_meshes, transfers
// the identity's shape onto the motion with a tstn method (dt, cpst, tstn[:model.pt]), writes the
// result frames, and prints each frame's Hausdorff distance to the ground truth (TRUTH_DIR, the
// same frame names). The per-vertex error is stored on each result as the property map
// "v:tstn_error". Exit 0 on success, 1 on failure.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "tstn/cgal/surface_mesh.h"
#include "tstn/evaluation/metrics/hausdorff.h"

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace fs = std::filesystem;

Mesh read(const fs::path& path) {
  Mesh m;
  if (!CGAL::IO::read_polygon_mesh(path.string(), m)) throw std::runtime_error("cannot read " + path.string());
  return m;
}

std::vector<fs::path> frames_in(const fs::path& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().extension() == ".off") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

int main(int argc, char** argv) {
  if (argc != 7) {
    std::cerr << "usage: cgal_pipeline METHOD IDENTITY.off SOURCE_REST.off MOTION_DIR TRUTH_DIR OUT_DIR\n";
    return 2;
  }
  try {
    const std::string method = argv[1];
    const Mesh identity = read(argv[2]);
    std::vector<Mesh> motion;
    const auto names = frames_in(argv[4]);
    for (const auto& f : names) motion.push_back(read(f));

    tstn::MethodOptions options;
    tstn::cgal::SurfaceMeshTransfer<Kernel::Point_3> transfer(method, options);
    if (transfer.method().needs_source_rest()) transfer.set_source_rest(read(argv[3]));
    std::vector<Mesh> result = transfer.transfer(identity, motion);

    fs::create_directories(argv[6]);
    double worst = 0.0;
    for (std::size_t t = 0; t < result.size(); ++t) {
      const Mesh truth = read(fs::path(argv[5]) / names[t].filename());
      tstn::cgal::add_per_vertex_error(result[t], truth);
      const double h = tstn::eval::vertex_hausdorff(tstn::cgal::to_mesh(result[t]).V, tstn::cgal::to_mesh(truth).V).value;
      worst = std::max(worst, h);
      std::cout << names[t].filename().string() << ": Hausdorff to truth " << h << " m\n";
      CGAL::IO::write_polygon_mesh((fs::path(argv[6]) / names[t].filename()).string(), result[t],
                                   CGAL::parameters::stream_precision(17));
    }
    std::cout << method << ": " << result.size() << " frames, worst Hausdorff " << worst << " m, "
              << transfer.timings().prepare_seconds << " s preparing, " << transfer.timings().total_seconds
              << " s in all\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cgal_pipeline: " << e.what() << "\n";
    return 1;
  }
}
