// The body the fitting tests fit: the procedural body at 1,500 vertices, built once per test process.
#pragma once

#include "tstn/geometry/bodies/procedural_body.h"

namespace tstn::test {

inline const geometry::ProceduralBody& fitting_body() {
  static const geometry::ProceduralBody b([] {
    geometry::ProceduralBodyOptions o;
    o.target_vertices = 1500;
    return o;
  }());
  return b;
}

}  // namespace tstn::test
