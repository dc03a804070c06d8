// fit_scan BODY IDENTITY.off MOTION_DIR TRUTH_DIR OUT_DIR
//
// Remeshes an identity with CGAL's isotropic remeshing (so that it has a scanner's topology, not the
// template's), fits the body's template to it (tstn::cgal::fit_template), prints the fit's report,
// then gives the fitted identity the motion (a folder of .off frames on the body's template) by
// deformation transfer, writes the frames, and prints each one's RMSD to the truth (TRUTH_DIR,
// same frame names). Exit 0 on success, 1 on failure or a poor fit.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "tstn/cgal/fit_template.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/geometry/bodies/load_body_model.h"

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace fs = std::filesystem;

Mesh read(const fs::path& path) {
  Mesh m;
  if (!CGAL::IO::read_polygon_mesh(path.string(), m)) throw std::runtime_error("cannot read " + path.string());
  return m;
}

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: fit_scan BODY IDENTITY.off MOTION_DIR TRUTH_DIR OUT_DIR\n";
    return 2;
  }
  try {
    const tstn::geometry::BodyModel::Ptr body = tstn::geometry::load_body_model(argv[1]);
    Mesh scan = read(argv[2]);
    CGAL::Polygon_mesh_processing::isotropic_remeshing(faces(scan), 0.02, scan);
    scan.collect_garbage();
    std::cout << "scan: " << scan.number_of_vertices() << " vertices (the template has " << body->num_vertices() << ")\n";

    const tstn::geometry::FitTemplateResult fit = tstn::cgal::fit_template(*body, scan);
    const auto& report = fit.report;
    std::cout << "fit: scan to template mean " << 1e3 * report.scan_to_template.mean << " mm, 95% "
              << 1e3 * report.scan_to_template.p95 << " mm; coverage " << 100.0 * report.coverage << " %; "
              << fit.seconds.total << " s\n";
    if (report.poor) {
      std::cerr << "fit_scan: poor fit: " << report.problem << "\n";
      return 1;
    }

    std::vector<fs::path> names;
    for (const auto& e : fs::directory_iterator(argv[3])) {
      if (e.path().extension() == ".off") names.push_back(e.path());
    }
    std::sort(names.begin(), names.end());
    std::vector<Mesh> motion;
    for (const auto& f : names) motion.push_back(read(f));
    tstn::cgal::SurfaceMeshTransfer<Kernel::Point_3> transfer("dt");
    transfer.set_source_rest(tstn::cgal::to_surface_mesh<Kernel::Point_3>(body->rest_mesh(Eigen::VectorXd())));
    const Mesh identity = tstn::cgal::to_surface_mesh<Kernel::Point_3>(fit.rest);
    const std::vector<Mesh> result = transfer.transfer(identity, motion);

    fs::create_directories(argv[5]);
    double worst = 0.0;
    for (std::size_t t = 0; t < result.size(); ++t) {
      tstn::geometry::Vertices out = tstn::cgal::to_mesh(result[t]).V, truth = tstn::cgal::to_mesh(read(fs::path(argv[4]) / names[t].filename())).V;
      // The fitted identity stands where the scan stood: compare shapes, centroid on centroid.
      out.rowwise() -= out.colwise().mean() - truth.colwise().mean();
      const double e = tstn::eval::rmsd(out, truth);
      worst = std::max(worst, e);
      std::cout << names[t].filename().string() << ": RMSD to truth " << 1e3 * e << " mm\n";
      CGAL::IO::write_polygon_mesh((fs::path(argv[5]) / names[t].filename()).string(), result[t],
                                   CGAL::parameters::stream_precision(17));
    }
    std::cout << "dt on the fitted scan: " << result.size() << " frames, worst RMSD " << 1e3 * worst << " mm\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "fit_scan: " << e.what() << "\n";
    return 1;
  }
}
