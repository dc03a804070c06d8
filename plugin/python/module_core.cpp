// tstn._core: everything but the networks' libtorch (CMakeLists.txt here).
#include "bind_core.h"
#include "bind_methods.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "tstn without libtorch: meshes, bodies, motions, metrics, the fit, and the non-network methods";
  tstn::python::define_core(m);
  tstn::python::define_methods(m);
}
