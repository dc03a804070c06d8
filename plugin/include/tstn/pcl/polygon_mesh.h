// The PCL adapter: pcl::PolygonMesh in and out of tstn's core Mesh, and ShapeTransfer, a transfer
// object in PCL's setInput.../compute style. Positions are read from the cloud's x, y, z fields
// (FLOAT32 or FLOAT64) and written back into the same fields, so every other field (normals,
// colour) and the vertex order survive. Link tstn::pcl.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <pcl/PolygonMesh.h>

#include "tstn/methods/registry.h"
#include "tstn/methods/transfer_method.h"

namespace tstn::pcl {

// PolygonMesh -> Mesh. Throws tstn::InvalidInput, naming `what`, for a cloud without x, y and z
// fields of a float type, a polygon that is not a triangle (naming it) or an index out of range.
geometry::Mesh to_mesh(const ::pcl::PolygonMesh& mesh, const std::string& what = "the PolygonMesh");

// Mesh -> a fresh PolygonMesh with a FLOAT32 x, y, z cloud (PCL's PointXYZ layout) and triangles.
::pcl::PolygonMesh to_polygon_mesh(const geometry::Mesh& mesh);

// A copy of `like` whose point i moves to V.row(i); other fields are kept. Throws
// tstn::InvalidInput when the counts differ.
::pcl::PolygonMesh with_positions(const ::pcl::PolygonMesh& like, const geometry::Vertices& V);

class ShapeTransfer {
 public:
  using Ptr = std::shared_ptr<ShapeTransfer>;
  using ConstPtr = std::shared_ptr<const ShapeTransfer>;

  // method  a registry name ("tstn", "npt", "dt", "cpst") or "name:model-file".
  explicit ShapeTransfer(const std::string& method = "tstn", const MethodOptions& options = {});

  void setInputIdentity(const ::pcl::PolygonMesh::ConstPtr& identity);
  void setInputMotion(const std::vector<::pcl::PolygonMesh::ConstPtr>& motion);
  // dt and cpst: the source body at rest.
  void setSourceRest(const ::pcl::PolygonMesh::ConstPtr& rest);

  // Writes one PolygonMesh per motion frame: the identity's mesh with the transferred positions.
  // Throws tstn::InvalidInput when an input is missing or invalid (before anything is written).
  void compute(std::vector<::pcl::PolygonMesh>& output);

  const TransferTimings& getTimings() const { return timings_; }
  TransferMethod& getMethod() { return *method_; }

 private:
  TransferMethod::Ptr method_;
  ::pcl::PolygonMesh::ConstPtr identity_;
  std::vector<::pcl::PolygonMesh::ConstPtr> motion_;
  TransferTimings timings_;
};

}  // namespace tstn::pcl
