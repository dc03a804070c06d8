// Body-part contacts and interpenetration (docs/design.md, Evaluation, Contacts). A contact is a pair of
// vertices on different body parts, closer than epsilon, whose parts are neither adjacent on the
// skeleton nor share a mesh edge (those always touch). A penetration is a vertex that lies behind
// the surface of another such part. Vertices stand in for surface points: at the templates'
// resolution (1 to 3 cm between vertices) this is the limit of what a contact can resolve.
#pragma once

#include <utility>
#include <vector>

#include "tstn/geometry/bodies/skeleton.h"
#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

class BodyParts {
 public:
  // labels  #V part indices in [0, #J) (BodyModel::part_labels); parents  the skeleton's parents;
  // F  the template's faces. Throws tstn::InvalidInput for a label outside the skeleton.
  BodyParts(std::vector<int> labels, const std::vector<int>& parents, const Faces& F);

  const std::vector<int>& labels() const { return labels_; }
  const Faces& faces() const { return faces_; }
  int num_parts() const { return parts_; }
  // Whether vertices on parts p and q can be in contact.
  bool can_touch(int p, int q) const { return !excluded_[static_cast<std::size_t>(p * parts_ + q)]; }

 private:
  std::vector<int> labels_;
  Faces faces_;
  int parts_ = 0;
  std::vector<bool> excluded_;
};

struct Contact {
  Eigen::Index a = -1, b = -1;  // vertices, a < b
};

// Every contact of a pose: V  #V by 3. Pairs are sorted. Throws tstn::InvalidInput when the
// vertex count differs from the labels'.
std::vector<Contact> find_contacts(const Vertices& V, const BodyParts& parts, double epsilon = 0.01);

struct Penetration {
  Eigen::Index vertex = -1;
  Eigen::Index face = -1;          // the nearest face of another part, which the vertex is behind
  double depth = 0.0;              // distance to that face, metres
  Eigen::Vector3d surface_point;   // closest point on it
  Eigen::Vector3d normal;          // the surface's outward normal there (interpolated)
};

// Vertices lying inside the body behind another part's surface, up to max_depth (metres) deep; one
// CGAL AABB tree per body part over the pose's triangles finds the candidate faces. The side is judged against
// the interpolated vertex normal at the closest point.
std::vector<Penetration> find_penetrations(const Vertices& V, const BodyParts& parts, double max_depth = 0.03);

}  // namespace tstn::geometry
