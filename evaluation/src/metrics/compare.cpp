#include "tstn/evaluation/metrics/compare.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "tstn/evaluation/metrics/edge_error.h"
#include "tstn/evaluation/metrics/hausdorff.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/geometry/core/error.h"

namespace tstn::eval {
namespace {

std::string length(double metres) {
  std::ostringstream s;
  s << std::setprecision(3);
  if (std::abs(metres) < 0.01) {
    s << metres * 1000.0 << " mm";
  } else {
    s << metres << " m";
  }
  return s.str();
}

}  // namespace

Comparison compare(const geometry::MeshSequence& A, const geometry::MeshSequence& B) {
  Comparison c;
  c.frames = A.num_frames();
  c.vertices_a = A.num_vertices();
  c.vertices_b = B.num_vertices();
  const FrameSeries h = vertex_hausdorff(A, B);  // checks the frame counts and emptiness
  c.hausdorff = h.max;
  c.hausdorff_frame = h.worst_frame;
  c.corresponding = c.vertices_a == c.vertices_b;
  if (!c.corresponding) {
    c.rmsd = c.rmsd_mean = c.edge_error = std::nan("");
    return c;
  }
  const FrameSeries r = rmsd(A, B);
  c.rmsd = r.max;
  c.rmsd_mean = r.mean;
  c.rmsd_frame = r.worst_frame;
  for (Eigen::Index t = 0; t < c.frames; ++t) {
    const double e = edge_error(geometry::Mesh{A.frames[static_cast<std::size_t>(t)], A.F},
                                B.frames[static_cast<std::size_t>(t)]).mean;
    if (t == 0 || e > c.edge_error) {
      c.edge_error = e;
      c.edge_frame = t;
    }
  }
  return c;
}

Comparison compare(const geometry::Mesh& A, const geometry::Mesh& B) {
  geometry::MeshSequence a, b;
  a.F = A.F;
  a.frames = {A.V};
  b.F = B.F;
  b.frames = {B.V};
  return compare(a, b);
}

std::vector<std::string> exceeded(const Comparison& c, const Tolerances& t) {
  if (!c.corresponding && (std::isfinite(t.max_rmsd) || std::isfinite(t.max_edge_error))) {
    throw InvalidInput("RMSD and edge error need the same vertex count, got " + std::to_string(c.vertices_a) + " and " +
                           std::to_string(c.vertices_b),
                       {}, "compare meshes of one template, or threshold the Hausdorff distance only");
  }
  std::vector<std::string> out;
  auto frame = [&](Eigen::Index f) { return c.frames > 1 ? " (frame " + std::to_string(f) + ")" : std::string(); };
  if (c.hausdorff > t.max_hausdorff) {
    out.push_back("Hausdorff " + length(c.hausdorff) + " > " + length(t.max_hausdorff) + frame(c.hausdorff_frame));
  }
  if (c.corresponding && c.rmsd > t.max_rmsd) {
    out.push_back("RMSD " + length(c.rmsd) + " > " + length(t.max_rmsd) + frame(c.rmsd_frame));
  }
  if (c.corresponding && c.edge_error > t.max_edge_error) {
    std::ostringstream s;
    s << std::setprecision(3) << "edge error " << c.edge_error << " > " << t.max_edge_error << frame(c.edge_frame);
    out.push_back(s.str());
  }
  return out;
}

std::string summary(const Comparison& c) {
  std::ostringstream s;
  s << c.frames << (c.frames == 1 ? " frame, " : " frames, ");
  if (c.corresponding) {
    s << c.vertices_a << " vertices";
  } else {
    s << c.vertices_a << " and " << c.vertices_b << " vertices";
  }
  s << ": Hausdorff " << length(c.hausdorff);
  if (c.frames > 1) s << " (frame " << c.hausdorff_frame << ")";
  if (c.corresponding) {
    s << ", RMSD " << length(c.rmsd) << std::setprecision(3) << ", edge error " << 100.0 * c.edge_error << " %";
  }
  return s.str();
}

}  // namespace tstn::eval
