// The core triangle mesh of tstn: vertex positions and triangles, nothing else.
// Everything inside the library speaks Mesh and MeshSequence; CGAL and PCL types are converted at the
// edge, in the plugin adapters. Units are metres, Y up, +Z forward (docs/design.md, Data model).
#pragma once

#include <Eigen/Core>

namespace tstn::geometry {

// V  #V by 3 vertex positions (metres). Row-major, so one vertex is contiguous and a whole mesh
//    maps directly onto a [#V, 3] float or double buffer.
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// F  #F by 3 vertex indices of counter-clockwise triangles (outward normals by the right-hand rule).
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
// E  #E by 2 vertex indices of undirected edges, each with E(e,0) < E(e,1).
using Edges = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct Mesh {
  Vertices V;
  Faces F;

  Eigen::Index num_vertices() const { return V.rows(); }
  Eigen::Index num_faces() const { return F.rows(); }
};

}  // namespace tstn::geometry
