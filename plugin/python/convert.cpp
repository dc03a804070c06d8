#include "convert.h"

#include <climits>
#include <filesystem>
#include <sstream>
#include <vector>

#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/validate_mesh.h"

namespace tstn::python {

namespace {

std::string type_name(const py::handle& object) {
  return py::str(py::type::handle_of(object).attr("__name__"));
}

std::string shape_of(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s << (k ? ", " : "") << a.shape(k);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// `object` as a float64 C-contiguous array (a float32 one converted), or an InvalidInput naming it.
py::array_t<double, py::array::c_style> float_array(const py::handle& object, const std::string& what) {
  // Real numbers only: forcecast alone would take a complex array's real part, booleans and strings.
  const py::array any = py::array::ensure(object);
  if (!any) PyErr_Clear();
  const char kind = any ? any.dtype().kind() : '?';
  if (!any || (any.size() > 0 && kind != 'f' && kind != 'i' && kind != 'u')) {
    throw InvalidInput(what + " must be an array of real numbers, got " +
                       (any ? "dtype " + std::string(py::str(any.dtype())) : "a " + type_name(object)));
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(any);
}

geometry::Vertices rows_from(const double* data, py::ssize_t rows) {
  geometry::Vertices V(rows, 3);
  std::copy(data, data + rows * 3, V.data());
  return V;
}

}  // namespace

bool is_path(const py::handle& object) {
  return py::isinstance<py::str>(object) || py::isinstance(object, py::module_::import("os").attr("PathLike"));
}

std::string path_of(const py::handle& object) {
  return py::str(py::module_::import("os").attr("fspath")(object));
}

geometry::Vertices vertices_from(const py::handle& array, const std::string& what) {
  const auto a = float_array(array, what);
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw InvalidInput(what + " must have the shape [V, 3], got " + shape_of(a));
  }
  return rows_from(a.data(), a.shape(0));
}

geometry::Faces faces_from(const py::handle& array, const std::string& what) {
  auto a = py::array::ensure(array);
  if (!a) {
    PyErr_Clear();
    throw InvalidInput(what + " must be a numpy array of integers");
  }
  if (a.size() > 0 && a.dtype().kind() != 'i' && a.dtype().kind() != 'u') {
    throw InvalidInput(what + " must hold integers, got dtype " + std::string(py::str(a.dtype())));
  }
  if (a.dtype().kind() == 'u' && a.itemsize() == 8 && a.size() > 0) {
    const auto big = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    for (py::ssize_t k = 0; k < big.size(); ++k) {
      if (big.data()[k] > static_cast<std::uint64_t>(INT_MAX)) {
        throw InvalidInput(what + ": face " + std::to_string(k / 3) + " has the vertex index " +
                           std::to_string(big.data()[k]) + ", outside [0, 2^31)");
      }
    }
  }
  const auto ints = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  if (ints.ndim() != 2 || ints.shape(1) != 3) {
    throw InvalidInput(what + " must have the shape [F, 3], got " + shape_of(ints));
  }
  geometry::Faces F(ints.shape(0), 3);
  const std::int64_t* in = ints.data();
  for (py::ssize_t k = 0; k < ints.size(); ++k) {
    if (in[k] < 0 || in[k] > INT_MAX) {
      throw InvalidInput(what + ": face " + std::to_string(k / 3) + " has the vertex index " + std::to_string(in[k]) +
                         ", outside [0, 2^31)");
    }
    F.data()[k] = static_cast<int>(in[k]);
  }
  return F;
}

Eigen::VectorXd beta_from(const py::handle& beta, const std::string& what) {
  if (beta.is_none()) return {};
  const auto a = float_array(beta, what);
  if (a.ndim() != 1) throw InvalidInput(what + " must be one-dimensional, got the shape " + shape_of(a));
  Eigen::VectorXd b(a.shape(0));
  std::copy(a.data(), a.data() + a.shape(0), b.data());
  if (!b.allFinite()) throw InvalidInput(what + " holds a value that is not finite");
  return b;
}

std::shared_ptr<const geometry::Mesh> borrow_mesh(const py::handle& object, const std::string& what,
                                                  const geometry::Faces& faces) {
  if (py::isinstance<geometry::Mesh>(object)) {
    const geometry::Mesh& mesh = object.cast<const geometry::Mesh&>();
    geometry::validate_points(mesh.V, {what});  // its writable view may have been given a NaN
    return std::shared_ptr<const geometry::Mesh>(std::shared_ptr<void>(), &mesh);
  }
  return std::make_shared<const geometry::Mesh>(mesh_from(object, what, faces));
}

std::shared_ptr<const geometry::MeshSequence> borrow_sequence(const py::handle& object, const std::string& what,
                                                              const geometry::Faces& faces, double fps) {
  if (py::isinstance<geometry::MeshSequence>(object)) {
    const geometry::MeshSequence& sequence = object.cast<const geometry::MeshSequence&>();
    for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
      at_frame(static_cast<long>(t), [&] { geometry::validate_points(sequence.frames[t], {what}); });
    }
    return std::shared_ptr<const geometry::MeshSequence>(std::shared_ptr<void>(), &sequence);
  }
  if (py::isinstance<geometry::Mesh>(object)) {  // one mesh as a sequence of one frame
    geometry::MeshSequence one;
    one.F = object.cast<const geometry::Mesh&>().F;
    one.fps = fps;
    one.frames.push_back(borrow_mesh(object, what)->V);
    return std::make_shared<const geometry::MeshSequence>(std::move(one));
  }
  return std::make_shared<const geometry::MeshSequence>(sequence_from(object, what, faces, fps));
}

geometry::Mesh mesh_from(const py::handle& object, const std::string& what, const geometry::Faces& faces) {
  if (py::isinstance<geometry::Mesh>(object)) return object.cast<const geometry::Mesh&>();
  if (is_path(object)) return geometry::read_mesh(path_of(object));
  geometry::Mesh mesh{vertices_from(object, what), faces};
  if (mesh.F.rows() > 0) {
    geometry::validate_mesh(mesh, {what}, false);
  } else {
    geometry::validate_points(mesh.V, {what});
  }
  return mesh;
}

bool is_sequence(const py::handle& object) {
  if (py::isinstance<geometry::MeshSequence>(object)) return true;
  if (py::isinstance<py::array>(object)) return object.cast<py::array>().ndim() == 3;
  if (is_path(object)) {
    std::error_code ec;
    return !geometry::is_mesh_path(path_of(object)) || std::filesystem::is_directory(path_of(object), ec);
  }
  return false;
}

geometry::MeshSequence sequence_from(const py::handle& object, const std::string& what, const geometry::Faces& faces,
                                     double fps) {
  if (py::isinstance<geometry::MeshSequence>(object)) return object.cast<const geometry::MeshSequence&>();
  if (is_path(object)) {
    geometry::SequenceReadOptions options;
    options.fps = fps;
    return geometry::read_sequence(path_of(object), options);
  }
  const auto a = float_array(object, what);
  if (a.ndim() != 3 || a.shape(2) != 3) {
    throw InvalidInput(what + " must be a tstn.Sequence or have the shape [T, V, 3], got " + shape_of(a));
  }
  if (a.shape(0) == 0) throw InvalidInput(what + " has no frame");
  geometry::MeshSequence sequence;
  sequence.F = faces;
  sequence.fps = fps;
  const py::ssize_t frame = a.shape(1) * 3;
  for (py::ssize_t t = 0; t < a.shape(0); ++t) {
    sequence.frames.push_back(rows_from(a.data() + t * frame, a.shape(1)));
    at_frame(static_cast<long>(t), [&] { geometry::validate_points(sequence.frames.back(), {what}); });
  }
  return sequence;
}

Body body_from(const py::handle& body, int decimate) {
  if (body.is_none()) return Body{geometry::load_body_model(geometry::kDefaultBody, decimate), geometry::kDefaultBody, decimate};
  if (py::isinstance<Body>(body)) {
    Body b = body.cast<Body>();
    if (decimate != 0 && decimate != b.decimate) {
      throw InvalidInput("decimate=" + std::to_string(decimate) + " with a tstn.Body made with decimate=" +
                         std::to_string(b.decimate), {}, "give the decimation to tstn.Body, or a body description");
    }
    return b;
  }
  if (py::isinstance<py::str>(body)) {
    const std::string spec = body.cast<std::string>();
    return Body{geometry::load_body_model(spec, decimate), spec, decimate};
  }
  throw InvalidInput("body must be a tstn.Body or a body description such as \"procedural:1000\", got a " +
                     type_name(body));
}

void make_read_only(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

namespace {

template <typename T>
py::array rows_view(const T* data, Eigen::Index rows, const py::handle& owner, bool writable) {
  py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(rows), py::ssize_t{3}},
              {static_cast<py::ssize_t>(3 * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))}, data, owner);
  if (!writable) make_read_only(a);
  return a;
}

}  // namespace

py::array view(const double* data, Eigen::Index rows, const py::handle& owner, bool writable) {
  return rows_view(data, rows, owner, writable);
}

py::array view(const int* data, Eigen::Index rows, const py::handle& owner, bool writable) {
  return rows_view(data, rows, owner, writable);
}

py::array stacked_frames(const geometry::MeshSequence& sequence) {
  const py::ssize_t T = sequence.num_frames(), V = sequence.num_vertices();
  py::array_t<double> out({T, V, py::ssize_t{3}});
  double* data = out.mutable_data();
  for (const auto& frame : sequence.frames) data = std::copy(frame.data(), frame.data() + V * 3, data);
  return out;
}

namespace {

// The exception types, held for the life of the process (a module cannot be unloaded).
struct ErrorTypes {
  py::handle error, invalid_input, io_error, model_error;
};
ErrorTypes& error_types() {
  static ErrorTypes types;
  return types;
}

void raise(const py::handle& type, const Error& e) {
  py::object instance = type(e.what());
  instance.attr("reason") = e.reason();
  instance.attr("file") = e.where().file.empty() ? py::object(py::none()) : py::object(py::str(e.where().file));
  instance.attr("line") = e.where().line < 0 ? py::object(py::none()) : py::object(py::int_(e.where().line));
  instance.attr("frame") = e.where().frame < 0 ? py::object(py::none()) : py::object(py::int_(e.where().frame));
  instance.attr("hint") = e.hint();
  // OSError's `filename` stays unset: set, it replaces the message in str() with "[Errno None] ...".
  PyErr_SetObject(type.ptr(), instance.ptr());
}

}  // namespace

void create_error_types(py::module_& module) {
  ErrorTypes& t = error_types();
  auto make = [&](const char* name, py::tuple bases, const char* doc) {
    PyObject* type = PyErr_NewExceptionWithDoc((std::string("tstn.") + name).c_str(), doc, bases.ptr(), nullptr);
    if (!type) throw py::error_already_set();
    module.add_object(name, py::handle(type));
    return py::handle(type);
  };
  t.error = make("Error", py::make_tuple(py::handle(PyExc_Exception)),
                 "An error a caller can fix: what is wrong, where (file, line, frame) and what to do. Attributes: "
                 "reason, file, line, frame, hint.");
  t.invalid_input = make("InvalidInput", py::make_tuple(t.error, py::handle(PyExc_ValueError)),
                         "The input (a file, an array, an argument) is malformed or inconsistent.");
  t.io_error = make("IoError", py::make_tuple(t.error, py::handle(PyExc_OSError)),
                    "A file could not be opened, read or written.");
  t.model_error = make("ModelError", py::make_tuple(t.error),
                       "A model (body model, network checkpoint) is missing, corrupt or does not match the data.");
}

void register_error_translator(const py::module_& core) {
  ErrorTypes& t = error_types();
  if (!t.error) {
    t.error = py::object(core.attr("Error")).release();
    t.invalid_input = py::object(core.attr("InvalidInput")).release();
    t.io_error = py::object(core.attr("IoError")).release();
    t.model_error = py::object(core.attr("ModelError")).release();
  }
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      raise(error_types().invalid_input, e);
    } catch (const IoError& e) {
      raise(error_types().io_error, e);
    } catch (const ModelError& e) {
      raise(error_types().model_error, e);
    } catch (const Error& e) {
      raise(error_types().error, e);
    }
  });
}

Report reporter(const py::object& progress) {
  PyObject* callback = progress.is_none() ? nullptr : progress.ptr();
  return [callback](std::size_t done, std::size_t total) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callback) py::reinterpret_borrow<py::object>(callback)(done, total);
  };
}

}  // namespace tstn::python
