// The method bindings that both extension modules define (bind_methods.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace tstn::python {

// Defines methods(), transfer() and evaluate_json() on `m`.
void define_methods(pybind11::module_& m);

}  // namespace tstn::python
