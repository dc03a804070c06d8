// The tstn._core bindings that need no method registry (bind_core.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace tstn::python {

// Defines the error types, Mesh, Sequence, Body, the readers and writers, load_motion, the metrics,
// compare and fit on `m`.
void define_core(pybind11::module_& m);

}  // namespace tstn::python
