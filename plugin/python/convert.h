// What the Python bindings share (docs/python.md): numpy arrays to and from tstn's meshes and
// sequences, the error types, and running a long call with the GIL released and Ctrl-C honoured.
//
// Arrays in: vertices [V, 3] (one mesh) or [T, V, 3] (a sequence), float64 or float32; faces
// [F, 3] of any integer type. They are copied into tstn's row-major buffers (float32 converted).
// Arrays out: a Mesh's vertices and faces, a Body's faces and a Sequence's frames are views of the
// C++ buffers that keep their owner alive; nothing is copied.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::python {

namespace py = pybind11;

// A body model and the description it was made from, which a network method needs to find the
// shipped model trained on it.
struct Body {
  geometry::BodyModel::Ptr model;
  std::string spec;
  int decimate = 0;
};

// Whether `object` is a str or os.PathLike, and the path it names.
bool is_path(const py::handle& object);
std::string path_of(const py::handle& object);

// A tstn.Body, a body description ("makehuman:FOLDER", decimated to `decimate`), or None for the
// commands' default body. Throws tstn::InvalidInput for another type, or a decimation that a
// tstn.Body was not made with.
Body body_from(const py::handle& body, int decimate = 0);

// [N, 3] float vertices. Throws tstn::InvalidInput naming `what` and the shape otherwise.
geometry::Vertices vertices_from(const py::handle& array, const std::string& what);
// [F, 3] integer faces, each index in [0, 2^31). Throws tstn::InvalidInput otherwise.
geometry::Faces faces_from(const py::handle& array, const std::string& what);
// A shape vector from None (the mean shape) or a 1-D sequence of numbers.
Eigen::VectorXd beta_from(const py::handle& beta, const std::string& what);

// A tstn.Mesh, a path (read_mesh), or a [V, 3] array with `faces` (which may be empty: then the
// mesh has none and only its vertices are used). borrow_mesh hands a tstn.Mesh's own mesh out
// without a copy (valid while `object` lives, as an argument does through the call).
std::shared_ptr<const geometry::Mesh> borrow_mesh(const py::handle& object, const std::string& what,
                                                  const geometry::Faces& faces = {});
geometry::Mesh mesh_from(const py::handle& object, const std::string& what, const geometry::Faces& faces = {});
// A tstn.Sequence, a path (read_sequence), or a [T, V, 3] array with `faces`; borrowed as above
// (and a tstn.Mesh as a sequence of one frame). A borrowed mesh or sequence is checked for
// coordinates that are not finite, which its writable views may have been given.
std::shared_ptr<const geometry::MeshSequence> borrow_sequence(const py::handle& object, const std::string& what,
                                                              const geometry::Faces& faces = {}, double fps = 30.0);
geometry::MeshSequence sequence_from(const py::handle& object, const std::string& what,
                                     const geometry::Faces& faces = {}, double fps = 30.0);
// Whether `object` is a tstn.Sequence or a [T, V, 3] array rather than one mesh.
bool is_sequence(const py::handle& object);

// A read-only or writable [rows, 3] view of a row-major buffer that `owner` keeps alive.
py::array view(const double* data, Eigen::Index rows, const py::handle& owner, bool writable);
py::array view(const int* data, Eigen::Index rows, const py::handle& owner, bool writable);
// Clears the array's writable flag.
void make_read_only(py::array& array);
// A new [T, V, 3] array holding every frame.
py::array stacked_frames(const geometry::MeshSequence& sequence);

// The Python exception types of tstn.Error and its subclasses, made by tstn._core and looked up by
// tstn._network, and the translator that raises them with the C++ message, its parts as attributes
// (reason, file, line, frame, hint).
void create_error_types(py::module_& module);
void register_error_translator(const py::module_& core);

// Runs `work` with the GIL released. `report(done, total)` is what the long call passes as its
// progress callback: it takes the GIL, raises KeyboardInterrupt (through the call) when Ctrl-C was
// pressed, and calls the user's `progress` when it is not None.
// `report` holds `progress` borrowed: copies of it may be made and dropped without the GIL.
using Report = std::function<void(std::size_t done, std::size_t total)>;
Report reporter(const py::object& progress);

template <typename Work>
decltype(auto) interruptible(const py::object& progress, Work&& work) {
  const Report report = reporter(progress);
  py::gil_scoped_release release;
  return work(report);
}

}  // namespace tstn::python
