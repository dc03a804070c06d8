// Combinatorial facts about a triangle mesh: counts, boundary, manifoldness, orientation,
// connected components and the Euler characteristic. `tstn info` prints this.
#pragma once

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct TopologyReport {
  Eigen::Index vertices = 0;               // #V, referenced or not
  Eigen::Index unreferenced_vertices = 0;  // vertices in no face
  Eigen::Index faces = 0;                  // #F
  Eigen::Index edges = 0;                  // undirected edges
  Eigen::Index boundary_edges = 0;         // edges in exactly one face
  Eigen::Index nonmanifold_edges = 0;      // edges in three or more faces
  Eigen::Index nonmanifold_vertices = 0;   // vertices whose faces do not form one fan
  Eigen::Index misoriented_edges = 0;      // two-face edges traversed the same way by both faces
  Eigen::Index degenerate_faces = 0;       // faces that repeat a vertex index
  Eigen::Index components = 0;             // face-connected components
  long euler_characteristic = 0;           // V - E + F over referenced vertices

  // Every edge in at most two faces, every vertex a single fan, no repeated-index face.
  bool is_manifold() const {
    return nonmanifold_edges == 0 && nonmanifold_vertices == 0 && degenerate_faces == 0;
  }
  bool is_closed() const { return boundary_edges == 0; }
  // Closed, manifold and consistently oriented: it bounds a volume.
  bool is_watertight() const { return is_manifold() && is_closed() && misoriented_edges == 0; }
};

// F             #F by 3 triangles (indices must be in range)
// num_vertices  #V
TopologyReport topology_report(const Faces& F, Eigen::Index num_vertices);

}  // namespace tstn::geometry
