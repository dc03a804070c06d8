// The one translation unit with PCL headers.
#include "tstn/pcl/polygon_mesh.h"

#include <cstring>
#include <string>

#include <pcl/PCLPointField.h>

#include "tstn/geometry/core/error.h"

namespace tstn::pcl {
namespace {

struct Xyz {
  const ::pcl::PCLPointField* field[3] = {nullptr, nullptr, nullptr};
};

Xyz xyz_fields(const ::pcl::PCLPointCloud2& cloud, const std::string& what) {
  Xyz out;
  const char* names[3] = {"x", "y", "z"};
  for (const auto& f : cloud.fields) {
    for (int k = 0; k < 3; ++k) {
      if (f.name == names[k]) out.field[k] = &f;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const auto* f = out.field[k];
    if (!f) throw InvalidInput(what + " has no \"" + names[k] + "\" field in its cloud");
    if (f->datatype != ::pcl::PCLPointField::FLOAT32 && f->datatype != ::pcl::PCLPointField::FLOAT64) {
      throw InvalidInput(what + ": field \"" + names[k] + "\" is not FLOAT32 or FLOAT64");
    }
  }
  return out;
}

std::size_t num_points(const ::pcl::PCLPointCloud2& cloud, const std::string& what) {
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.point_step == 0 || cloud.data.size() < n * cloud.point_step) {
    throw InvalidInput(what + ": its cloud holds " + std::to_string(cloud.data.size()) + " bytes for " +
                       std::to_string(n) + " points of " + std::to_string(cloud.point_step) + " bytes");
  }
  return n;
}

}  // namespace

geometry::Mesh to_mesh(const ::pcl::PolygonMesh& mesh, const std::string& what) {
  const Xyz xyz = xyz_fields(mesh.cloud, what);
  const std::size_t n = num_points(mesh.cloud, what);
  if (n == 0) throw InvalidInput(what + " has no points");
  geometry::Mesh out;
  out.V.resize(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* point = mesh.cloud.data.data() + i * mesh.cloud.point_step;
    for (int k = 0; k < 3; ++k) {
      const auto* f = xyz.field[k];
      if (f->datatype == ::pcl::PCLPointField::FLOAT32) {
        float v;
        std::memcpy(&v, point + f->offset, sizeof v);
        out.V(static_cast<Eigen::Index>(i), k) = v;
      } else {
        double v;
        std::memcpy(&v, point + f->offset, sizeof v);
        out.V(static_cast<Eigen::Index>(i), k) = v;
      }
    }
  }
  out.F.resize(static_cast<Eigen::Index>(mesh.polygons.size()), 3);
  for (std::size_t p = 0; p < mesh.polygons.size(); ++p) {
    const auto& v = mesh.polygons[p].vertices;
    if (v.size() != 3) {
      throw InvalidInput(what + ": polygon " + std::to_string(p) + " has " + std::to_string(v.size()) +
                             " vertices; tstn takes triangle meshes",
                         {}, "triangulate the mesh first");
    }
    for (int k = 0; k < 3; ++k) {
      // pcl::index_t is signed or unsigned by PCL's build options: compare as a wide signed number.
      const long long index = static_cast<long long>(v[static_cast<std::size_t>(k)]);
      if (index < 0 || index >= static_cast<long long>(n)) {
        throw InvalidInput(what + ": polygon " + std::to_string(p) + " refers to point " + std::to_string(index) + " of " +
                           std::to_string(n));
      }
      out.F(static_cast<Eigen::Index>(p), k) = static_cast<int>(index);
    }
  }
  return out;
}

::pcl::PolygonMesh to_polygon_mesh(const geometry::Mesh& mesh) {
  ::pcl::PolygonMesh out;
  auto& cloud = out.cloud;
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    ::pcl::PCLPointField f;
    f.name = names[k];
    f.offset = static_cast<std::uint32_t>(4 * k);
    f.datatype = ::pcl::PCLPointField::FLOAT32;
    f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.point_step = 12;
  cloud.width = static_cast<std::uint32_t>(mesh.num_vertices());
  cloud.height = 1;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = true;
  cloud.data.resize(static_cast<std::size_t>(cloud.row_step));
  for (Eigen::Index i = 0; i < mesh.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float v = static_cast<float>(mesh.V(i, k));
      std::memcpy(cloud.data.data() + 12 * static_cast<std::size_t>(i) + 4 * static_cast<std::size_t>(k), &v, sizeof v);
    }
  }
  out.polygons.resize(static_cast<std::size_t>(mesh.num_faces()));
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    auto& p = out.polygons[static_cast<std::size_t>(f)].vertices;
    p = {static_cast<::pcl::index_t>(mesh.F(f, 0)), static_cast<::pcl::index_t>(mesh.F(f, 1)),
         static_cast<::pcl::index_t>(mesh.F(f, 2))};
  }
  return out;
}

::pcl::PolygonMesh with_positions(const ::pcl::PolygonMesh& like, const geometry::Vertices& V) {
  const Xyz xyz = xyz_fields(like.cloud, "the PolygonMesh");
  const std::size_t n = num_points(like.cloud, "the PolygonMesh");
  if (static_cast<Eigen::Index>(n) != V.rows()) {
    throw InvalidInput("the PolygonMesh has " + std::to_string(n) + " points, the result " + std::to_string(V.rows()));
  }
  ::pcl::PolygonMesh out = like;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* point = out.cloud.data.data() + i * out.cloud.point_step;
    for (int k = 0; k < 3; ++k) {
      const auto* f = xyz.field[k];
      if (f->datatype == ::pcl::PCLPointField::FLOAT32) {
        const float v = static_cast<float>(V(static_cast<Eigen::Index>(i), k));
        std::memcpy(point + f->offset, &v, sizeof v);
      } else {
        const double v = V(static_cast<Eigen::Index>(i), k);
        std::memcpy(point + f->offset, &v, sizeof v);
      }
    }
  }
  return out;
}

ShapeTransfer::ShapeTransfer(const std::string& method, const MethodOptions& options)
    : method_(create_method_from_spec(method, options)) {}

void ShapeTransfer::setInputIdentity(const ::pcl::PolygonMesh::ConstPtr& identity) { identity_ = identity; }
void ShapeTransfer::setInputMotion(const std::vector<::pcl::PolygonMesh::ConstPtr>& motion) { motion_ = motion; }
void ShapeTransfer::setSourceRest(const ::pcl::PolygonMesh::ConstPtr& rest) {
  if (!rest) throw InvalidInput("the source rest mesh is null");
  method_->set_source_rest(to_mesh(*rest, "the source rest mesh"));
}

void ShapeTransfer::compute(std::vector<::pcl::PolygonMesh>& output) {
  if (!identity_) throw InvalidInput("no identity: call setInputIdentity first");
  if (motion_.empty()) throw InvalidInput("no motion: call setInputMotion first");
  geometry::MeshSequence seq;
  for (std::size_t t = 0; t < motion_.size(); ++t) {
    if (!motion_[t]) throw InvalidInput("motion frame " + std::to_string(t) + " is null");
    geometry::Mesh frame = to_mesh(*motion_[t], "motion frame " + std::to_string(t));
    if (t == 0) seq.F = frame.F;
    seq.frames.push_back(std::move(frame.V));
  }
  const TransferResult result = method_->transfer(to_mesh(*identity_, "the identity"), seq);
  std::vector<::pcl::PolygonMesh> out;
  out.reserve(result.sequence.frames.size());
  for (const auto& V : result.sequence.frames) out.push_back(with_positions(*identity_, V));
  timings_ = result.timings;
  output.swap(out);
}

}  // namespace tstn::pcl
