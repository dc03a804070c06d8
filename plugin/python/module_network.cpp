// tstn._network: the method and evaluation bindings over the registry with the networks. It loads
// libtorch, so tstn/__init__.py imports it only when a network method is asked for.
#include "bind_methods.h"
#include "convert.h"

PYBIND11_MODULE(_network, m) {
  m.doc() = "tstn's methods with the networks (loads libtorch)";
  tstn::python::register_error_translator(pybind11::module_::import("tstn._core"));
  tstn::python::define_methods(m);
}
