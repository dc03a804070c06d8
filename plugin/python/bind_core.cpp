// tstn._core: meshes, sequences, bodies, motions, metrics and the fit (docs/python.md). The
// classes Mesh, Sequence and Body are defined here once; tstn._network takes them as arguments.
#include "bind_core.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "convert.h"
#include "tstn/evaluation/metrics/compare.h"
#include "tstn/evaluation/metrics/contact_score.h"
#include "tstn/evaluation/metrics/edge_error.h"
#include "tstn/evaluation/metrics/hausdorff.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/evaluation/metrics/surface_hausdorff.h"
#include "tstn/evaluation/metrics/velocity.h"
#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/version.h"
#include "tstn/geometry/fitting/fit_template.h"
#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/validate_mesh.h"
#include "tstn/geometry/motion/joint_map.h"
#include "tstn/geometry/motion/motion_source.h"

namespace tstn::python {

namespace {

using geometry::Mesh;
using geometry::MeshSequence;

Mesh make_mesh(const py::handle& vertices, const py::handle& faces) {
  Mesh mesh{vertices_from(vertices, "vertices"), faces.is_none() ? geometry::Faces() : faces_from(faces, "faces")};
  if (mesh.F.rows() > 0) {
    geometry::validate_mesh(mesh, {"Mesh"}, false);
  } else {
    geometry::validate_points(mesh.V, {"Mesh"});
  }
  return mesh;
}

MeshSequence make_sequence(const py::handle& vertices, const py::handle& faces, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw InvalidInput("fps must be a positive number");
  MeshSequence s = sequence_from(vertices, "vertices", faces.is_none() ? geometry::Faces() : faces_from(faces, "faces"), fps);
  if (s.F.rows() > 0) geometry::validate_mesh(s.frame(0), {"Sequence"}, false);
  return s;
}

// Copies `array` into V in place: V keeps its buffer, so that views of it stay valid.
void assign_vertices(geometry::Vertices& V, const py::handle& array) {
  const geometry::Vertices in = vertices_from(array, "vertices");
  geometry::validate_points(in, {"vertices"});
  if (in.rows() != V.rows()) {
    throw InvalidInput("vertices: the mesh has " + std::to_string(V.rows()) + " vertices and the array " +
                       std::to_string(in.rows()), {}, "make a new tstn.Mesh for another vertex count");
  }
  V = in;
}

long frame_index(const MeshSequence& s, long t) {
  const long T = static_cast<long>(s.num_frames());
  if (t < 0) t += T;
  if (t < 0 || t >= T) throw py::index_error("frame " + std::to_string(t) + " of a sequence of " + std::to_string(T));
  return t;
}

// [J, 3] axis-angle (the SMPL convention: direction the axis, length the angle in radians) or
// [J, 4] unit quaternions (w, x, y, z), one per joint, in the joint's parent frame.
geometry::Pose pose_from(const py::handle& rotations, const py::handle& translation, int joints) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(rotations);
  if (!a || a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 4)) {
    PyErr_Clear();
    throw InvalidInput("rotations must have the shape [J, 3] (axis-angle) or [J, 4] (quaternions w, x, y, z)");
  }
  if (a.shape(0) != joints) {
    throw InvalidInput("rotations has " + std::to_string(a.shape(0)) + " rows and the skeleton " + std::to_string(joints) +
                       " joints", {}, "give one rotation per joint of Body.joint_names, in its order");
  }
  geometry::Pose pose = geometry::Pose::identity(joints);
  for (int j = 0; j < joints; ++j) {
    const double* r = a.data() + j * a.shape(1);
    if (a.shape(1) == 3) {
      const Eigen::Vector3d w(r[0], r[1], r[2]);
      const double angle = w.norm();
      if (!std::isfinite(angle)) throw InvalidInput("rotations: joint " + std::to_string(j) + " is not finite");
      pose.rotations[j] = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Quaterniond::Identity();
    } else {
      Eigen::Quaterniond q(r[0], r[1], r[2], r[3]);
      if (!q.coeffs().allFinite() || q.norm() < 1e-12) {
        throw InvalidInput("rotations: the quaternion of joint " + std::to_string(j) + " is zero or not finite");
      }
      pose.rotations[j] = q.normalized();
    }
  }
  if (!translation.is_none()) {
    const Eigen::VectorXd t = beta_from(py::module_::import("numpy").attr("ravel")(translation), "translation");
    if (t.size() != 3) throw InvalidInput("translation must hold 3 numbers, got " + std::to_string(t.size()));
    pose.translation = t;
  }
  return pose;
}

py::dict series_dict(const eval::FrameSeries& s) {
  py::dict d;
  d["mean"] = s.mean;
  d["max"] = s.max;
  d["worst_frame"] = s.worst_frame;
  d["per_frame"] = py::array_t<double>(s.per_frame.size(), s.per_frame.data());
  return d;
}

py::dict hausdorff_dict(const eval::HausdorffResult& h) {
  py::dict d;
  d["value"] = h.value;
  d["a_to_b"] = h.a_to_b;
  d["b_to_a"] = h.b_to_a;
  d["where_a"] = h.where_a;
  d["where_b"] = h.where_b;
  return d;
}

py::dict edge_dict(const eval::EdgeError& e) {
  py::dict d;
  d["mean"] = e.mean;
  d["max"] = e.max;
  d["terms"] = e.terms;
  d["skipped_edges"] = e.skipped_edges;
  return d;
}

py::object rmsd(const py::object& a, const py::object& b) {
  if (is_sequence(a) || is_sequence(b)) {
    const auto A = borrow_sequence(a, "a"), B = borrow_sequence(b, "b");
    return series_dict(interruptible(py::none(), [&](const Report&) { return eval::rmsd(*A, *B); }));
  }
  const auto A = borrow_mesh(a, "a"), B = borrow_mesh(b, "b");
  return py::float_(eval::rmsd(A->V, B->V));
}

py::dict vertex_hausdorff(const py::object& a, const py::object& b) {
  if (is_sequence(a) || is_sequence(b)) {
    const auto A = borrow_sequence(a, "a"), B = borrow_sequence(b, "b");
    return series_dict(interruptible(py::none(), [&](const Report&) { return eval::vertex_hausdorff(*A, *B); }));
  }
  const auto A = borrow_mesh(a, "a"), B = borrow_mesh(b, "b");
  return hausdorff_dict(interruptible(py::none(), [&](const Report&) { return eval::vertex_hausdorff(A->V, B->V); }));
}

py::dict surface_hausdorff(const py::object& a, const py::object& b, double error_bound) {
  const auto A = borrow_mesh(a, "a"), B = borrow_mesh(b, "b");
  eval::SurfaceHausdorffOptions options;
  options.error_bound = error_bound;
  const auto h = interruptible(py::none(), [&](const Report&) { return eval::surface_hausdorff(*A, *B, options); });
  py::dict d;
  d["value"] = h.value;
  d["bound"] = h.bound;
  return d;
}

py::dict velocity_error(const py::object& truth, const py::object& prediction, double still_threshold) {
  eval::VelocityOptions options;
  options.still_threshold = still_threshold;
  const auto T = borrow_sequence(truth, "truth"), P = borrow_sequence(prediction, "prediction");
  const auto v = interruptible(py::none(), [&](const Report&) { return eval::velocity_error(*T, *P, options); });
  py::dict d;
  d["l2"] = v.l2;
  d["direction_degrees"] = v.direction_degrees;
  d["terms"] = v.terms;
  d["counted"] = v.counted;
  d["skipped"] = v.skipped;
  return d;
}

py::dict edge_error(const py::object& reference, const py::object& prediction) {
  const Mesh R = mesh_from(reference, "reference");
  if (R.F.rows() == 0) throw InvalidInput("reference has no faces, so it has no edges");
  if (is_sequence(prediction)) {
    const auto P = borrow_sequence(prediction, "prediction", R.F);
    return edge_dict(interruptible(py::none(), [&](const Report&) { return eval::edge_error(R, *P); }));
  }
  return edge_dict(eval::edge_error(R, borrow_mesh(prediction, "prediction")->V));
}

py::dict contact_score(const py::object& truth, const py::object& prediction, const py::object& body_arg,
                       double epsilon, double max_depth) {
  const Body body = body_from(body_arg);
  const auto T = borrow_sequence(truth, "truth", body.model->faces());
  const auto P = borrow_sequence(prediction, "prediction", body.model->faces());
  const geometry::BodyParts parts(body.model->part_labels(), body.model->skeleton().parents, body.model->faces());
  eval::ContactOptions options;
  options.epsilon = epsilon;
  options.max_depth = max_depth;
  const auto c = interruptible(py::none(), [&](const Report&) { return eval::contact_score(*T, *P, parts, options); });
  py::dict d;
  d["precision"] = c.precision;
  d["recall"] = c.recall;
  d["f1"] = c.f1;
  d["truth_contacts"] = c.truth_contacts;
  d["predicted_contacts"] = c.predicted_contacts;
  d["true_positives"] = c.true_positives;
  d["penetrating_per_frame"] = c.penetrating_per_frame;
  d["mean_depth"] = c.mean_depth;
  d["max_depth"] = c.max_depth;
  return d;
}

py::dict compare(const py::object& a, const py::object& b, const std::optional<double>& max_hausdorff,
                 const std::optional<double>& max_rmsd, const std::optional<double>& max_edge_error) {
  // As tstn compare: a tolerance is a finite number >= 0 (NaN compares false with everything).
  eval::Tolerances t;
  auto tolerance = [](const char* name, const std::optional<double>& given, double& into) {
    if (!given) return;
    if (!std::isfinite(*given) || *given < 0) {
      throw InvalidInput(std::string(name) + " must be a finite number of 0 or more, got " + std::to_string(*given));
    }
    into = *given;
  };
  tolerance("max_hausdorff", max_hausdorff, t.max_hausdorff);
  tolerance("max_rmsd", max_rmsd, t.max_rmsd);
  tolerance("max_edge_error", max_edge_error, t.max_edge_error);
  eval::Comparison c;
  if (is_sequence(a) || is_sequence(b)) {
    const auto A = borrow_sequence(a, "a"), B = borrow_sequence(b, "b");
    c = interruptible(py::none(), [&](const Report&) { return eval::compare(*A, *B); });
  } else {
    const auto A = borrow_mesh(a, "a"), B = borrow_mesh(b, "b");
    c = interruptible(py::none(), [&](const Report&) { return eval::compare(*A, *B); });
  }
  const std::vector<std::string> beyond = eval::exceeded(c, t);
  py::dict d;
  // Issue 31: with no tolerance nothing is checked, so nothing is "within".
  const bool checked = max_hausdorff || max_rmsd || max_edge_error;
  d["within"] = checked ? py::object(py::bool_(beyond.empty())) : py::object(py::none());
  d["exceeded"] = beyond;
  d["frames"] = c.frames;
  d["vertices_a"] = c.vertices_a;
  d["vertices_b"] = c.vertices_b;
  d["corresponding"] = c.corresponding;
  d["hausdorff"] = c.hausdorff;
  d["hausdorff_frame"] = c.hausdorff_frame;
  d["rmsd"] = c.rmsd;
  d["rmsd_mean"] = c.rmsd_mean;
  d["rmsd_frame"] = c.rmsd_frame;
  d["edge_error"] = c.edge_error;
  d["edge_frame"] = c.edge_frame;
  d["summary"] = eval::summary(c);
  return d;
}

Eigen::Vector3d up_from(const py::object& up) {
  if (up.is_none()) return Eigen::Vector3d::Zero();
  if (py::isinstance<py::str>(up)) {
    const std::string s = up.cast<std::string>();
    if (s == "auto") return Eigen::Vector3d::Zero();
    if ((s.size() == 1 || (s.size() == 2 && s[0] == '-')) && s.back() >= 'x' && s.back() <= 'z') {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(s.back() - 'x');
      return s[0] == '-' ? Eigen::Vector3d(-axis) : axis;
    }
    throw InvalidInput("up takes \"auto\", an axis (\"y\", \"-z\") or a 3-vector, got \"" + s + "\"");
  }
  const Eigen::VectorXd v = beta_from(up, "up");
  if (v.size() != 3 || !(v.norm() > 0)) throw InvalidInput("up must be a non-zero 3-vector");
  return v;
}

py::dict distances_dict(const geometry::DistanceSummary& s) {
  py::dict d;
  d["mean"] = s.mean;
  d["p95"] = s.p95;
  d["max"] = s.max;
  d["count"] = s.count;
  return d;
}

py::dict fit(const py::object& scan_arg, const py::object& body_arg, const py::object& normals, const py::object& up,
             bool refine, bool partial_scan, double scale, const py::object& progress) {
  const Body body = body_from(body_arg);
  if (!(scale > 0) || !std::isfinite(scale)) throw InvalidInput("scale must be a positive number");
  geometry::Scan scan;
  const bool is_mesh = py::isinstance<Mesh>(scan_arg) && scan_arg.cast<const Mesh&>().F.rows() > 0;
  if (!normals.is_none() && (is_path(scan_arg) || is_mesh)) {
    throw InvalidInput("normals are for a scan given as an [N, 3] array of points",
                       {}, "a file brings its own normals, and a mesh's are computed from its faces");
  }
  if (is_path(scan_arg)) {
    geometry::ScanReadOptions options;
    options.scale = scale;
    scan = geometry::read_scan(path_of(scan_arg), options);
  } else if (is_mesh) {
    Mesh mesh = scan_arg.cast<Mesh>();
    mesh.V *= scale;
    scan = geometry::make_scan(mesh, "scan");
  } else {
    geometry::Vertices points = mesh_from(scan_arg, "scan").V * scale;
    const geometry::Vertices n = normals.is_none() ? geometry::Vertices() : vertices_from(normals, "normals");
    if (n.rows() > 0 && n.rows() != points.rows()) {
      throw InvalidInput("normals has " + std::to_string(n.rows()) + " rows and the scan " +
                         std::to_string(points.rows()) + " points");
    }
    scan = geometry::make_scan(points, n, "point cloud");
  }
  geometry::FitTemplateOptions options;
  options.alignment.up = up_from(up);
  options.refine = refine;
  if (partial_scan) options.report.poor_template_mean = std::numeric_limits<double>::infinity();
  const geometry::FitTemplateResult r = interruptible(progress, [&](const Report& report) {
    options.progress = [&report](int done, int total, const std::string&) {
      report(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
    return geometry::fit_template(*body.model, scan, options);
  });
  py::dict report;
  report["scan"] = scan.name;
  report["scan_points"] = scan.points.rows();
  report["scan_is_point_cloud"] = scan.is_point_cloud();
  report["body"] = body.spec;
  report["template_vertices"] = body.model->num_vertices();
  report["scan_to_template"] = distances_dict(r.report.scan_to_template);
  report["template_to_scan"] = distances_dict(r.report.template_to_scan);
  report["coverage"] = r.report.coverage;
  report["coverage_tolerance"] = r.report.coverage_tolerance;
  report["poor"] = r.report.poor;
  report["problem"] = r.report.problem;
  py::dict beta;
  const auto names = body.model->shape_parameter_names();
  for (Eigen::Index k = 0; k < r.beta.size(); ++k) beta[py::str(names[static_cast<std::size_t>(k)])] = r.beta(k);
  report["beta"] = beta;
  report["scale"] = r.placement.scale;
  report["translation"] = py::make_tuple(r.placement.translation.x(), r.placement.translation.y(), r.placement.translation.z());
  report["body_iterations"] = r.body_iterations;
  report["refinement_iterations"] = r.refinement_iterations;
  py::dict seconds;
  seconds["alignment"] = r.seconds.alignment;
  seconds["body"] = r.seconds.body;
  seconds["refinement"] = r.seconds.refinement;
  seconds["report"] = r.seconds.report;
  seconds["total"] = r.seconds.total;
  report["seconds"] = seconds;
  py::dict out;
  out["fitted"] = r.fitted;
  out["rest"] = r.rest;
  out["body_fit"] = r.body_fit;
  out["beta"] = py::array_t<double>(r.beta.size(), r.beta.data());
  out["residual"] = py::array_t<double>(r.report.residual.size(), r.report.residual.data());
  out["report"] = report;
  return out;
}

void define_mesh(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", "A triangle mesh: vertices [V, 3] float64 (metres) and faces [F, 3] int32.")
      .def(py::init(&make_mesh), py::arg("vertices"), py::arg("faces") = py::none(),
           "Copies the arrays (float32 converted) and checks them: finite coordinates, face indices in range.")
      .def_property(
          "vertices", [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            return view(mesh.V.data(), mesh.V.rows(), self, true);
          },
          [](Mesh& mesh, const py::object& array) { assign_vertices(mesh.V, array); },
          "[V, 3] float64, a writable view of the mesh's own buffer (no copy). Assigning copies in place.")
      .def_property_readonly(
          "faces", [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            return view(mesh.F.data(), mesh.F.rows(), self, false);
          },
          "[F, 3] int32, a read-only view (no copy).")
      .def_property_readonly("num_vertices", &Mesh::num_vertices)
      .def_property_readonly("num_faces", &Mesh::num_faces)
      .def("__repr__", [](const Mesh& mesh) {
        return "tstn.Mesh(" + std::to_string(mesh.V.rows()) + " vertices, " + std::to_string(mesh.F.rows()) + " faces)";
      });

  py::class_<MeshSequence>(m, "Sequence",
                           "Frames of vertex positions over one face array, at a frame rate: a motion or a result.")
      .def(py::init(&make_sequence), py::arg("vertices"), py::arg("faces") = py::none(), py::arg("fps") = 30.0,
           "vertices [T, V, 3] (copied, float32 converted), faces [F, 3].")
      .def_property_readonly(
          "vertices",
          [](const MeshSequence& s) {
            py::array out = stacked_frames(s);
            make_read_only(out);
            return out;
          },
          "[T, V, 3] float64: a new array, read-only, since writing it would not reach the sequence (the frames "
          "are stored apart; seq[t] is a writable view of frame t). np.array(seq.vertices) is a copy to write.")
      .def_property_readonly(
          "faces", [](py::object self) {
            const MeshSequence& s = self.cast<const MeshSequence&>();
            return view(s.F.data(), s.F.rows(), self, false);
          },
          "[F, 3] int32, a read-only view (no copy).")
      .def_property(
          "fps", [](const MeshSequence& s) { return s.fps; },
          [](MeshSequence& s, double fps) {
            if (!(fps > 0) || !std::isfinite(fps)) throw InvalidInput("fps must be a positive number");
            s.fps = fps;
          },
          "Frames per second.")
      .def_property_readonly("num_frames", &MeshSequence::num_frames)
      .def_property_readonly("num_vertices", &MeshSequence::num_vertices)
      .def("__len__", &MeshSequence::num_frames)
      .def(
          "__getitem__",
          [](py::object self, long t) {
            const MeshSequence& s = self.cast<const MeshSequence&>();
            const auto& frame = s.frames[static_cast<std::size_t>(frame_index(s, t))];
            return view(frame.data(), frame.rows(), self, true);
          },
          py::arg("t"), "Frame t [V, 3]: a writable view (no copy); negative t counts from the end.")
      .def(
          "mesh", [](const MeshSequence& s, long t) { return s.frame(frame_index(s, t)); }, py::arg("t"),
          "Frame t as a tstn.Mesh (a copy).")
      .def("__repr__", [](const MeshSequence& s) {
        return "tstn.Sequence(" + std::to_string(s.num_frames()) + " frames, " + std::to_string(s.num_vertices()) +
               " vertices, " + std::to_string(s.F.rows()) + " faces, " + std::to_string(s.fps) + " fps)";
      });
}

void define_io(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::filesystem::path& path, const std::string& group, bool allow_point_cloud) {
        geometry::MeshReadOptions options;
        options.group = group;
        options.allow_point_cloud = allow_point_cloud;
        return geometry::read_mesh(path, options);
      },
      py::arg("path"), py::arg("group") = "", py::arg("allow_point_cloud") = false,
      "Reads an OBJ, PLY or OFF file (a PCD cloud with allow_point_cloud).");
  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, const py::object& mesh, const std::string& ply) {
        geometry::MeshWriteOptions options;
        if (ply == "ascii") {
          options.ply_encoding = geometry::PlyEncoding::kAscii;
        } else if (ply != "binary") {
          throw InvalidInput("ply takes \"binary\" or \"ascii\", got \"" + ply + "\"");
        }
        geometry::write_mesh(path, mesh_from(mesh, "mesh"), options);
      },
      py::arg("path"), py::arg("mesh"), py::arg("ply") = "binary",
      "Writes the mesh atomically in the format of the extension (.obj, .ply, .off, .stl).");
  m.def(
      "read_sequence",
      [](const std::filesystem::path& source, double fps) { return sequence_from(py::str(source.string()), "source", {}, fps); },
      py::arg("source"), py::arg("fps") = 30.0,
      "Reads a folder of frames, a frame_%04d.ply pattern, a .txt list or an .npz; fps when the source states none.");
  m.def(
      "write_sequence",
      [](const std::filesystem::path& target, const MeshSequence& sequence, const std::string& frame_pattern) {
        geometry::SequenceWriteOptions options;
        options.frame_pattern = frame_pattern;
        std::vector<std::string> paths;
        for (const auto& p : geometry::write_sequence(target.string(), sequence, options)) paths.push_back(p.string());
        return paths;
      },
      py::arg("target"), py::arg("sequence"), py::arg("frame_pattern") = "frame_%04d.ply",
      "Writes a folder, a list, an .npz or a .glb; returns the files written. A failure leaves none behind.");
}

void define_body(py::module_& m) {
  py::class_<Body>(m, "Body", "A body model: shape parameters (beta) and a pose give a mesh of fixed connectivity.")
      .def(py::init([](const std::string& spec, int decimate) {
             if (decimate < 0) throw InvalidInput("decimate must be 0 (none) or a vertex count");
             return Body{geometry::load_body_model(spec, decimate), spec, decimate};
           }),
           py::arg("spec") = geometry::kDefaultBody, py::arg("decimate") = 0,
           "spec: \"procedural[:VERTICES]\", \"makehuman:FOLDER\" or \"smpl:FILE.npz\"; decimate: a vertex count.")
      .def_readonly("spec", &Body::spec)
      .def_readonly("decimate", &Body::decimate)
      .def_property_readonly("name", [](const Body& b) { return b.model->name(); })
      .def_property_readonly("num_vertices", [](const Body& b) { return b.model->num_vertices(); })
      .def_property_readonly(
          "faces", [](py::object self) {
            const geometry::Faces& F = self.cast<const Body&>().model->faces();
            return view(F.data(), F.rows(), self, false);
          },
          "[F, 3] int32, a read-only view (no copy).")
      .def_property_readonly("joint_names", [](const Body& b) { return b.model->skeleton().names; })
      .def_property_readonly("parents", [](const Body& b) { return b.model->skeleton().parents; })
      .def_property_readonly("shape_parameter_names", [](const Body& b) { return b.model->shape_parameter_names(); })
      .def_property_readonly("part_labels", [](const Body& b) { return b.model->part_labels(); },
                             "The dominant joint of each vertex.")
      .def(
          "rest", [](const Body& b, const py::object& beta) { return b.model->rest_mesh(beta_from(beta, "beta")); },
          py::arg("beta") = py::none(), "The shaped body at rest (missing entries of beta are 0).")
      .def(
          "joints",
          [](const Body& b, const py::object& beta) {
            const geometry::JointPositions J = b.model->joints(beta_from(beta, "beta"));
            return py::array_t<double>({J.rows(), Eigen::Index{3}}, J.data());
          },
          py::arg("beta") = py::none(), "[J, 3] joint positions of the shaped rest.")
      .def(
          "pose",
          [](const Body& b, const py::object& rotations, const py::object& translation, const py::object& beta) {
            const geometry::Pose pose = pose_from(rotations, translation, b.model->skeleton().size());
            return b.model->posed_mesh(beta_from(beta, "beta"), pose);
          },
          py::arg("rotations"), py::arg("translation") = py::none(), py::arg("beta") = py::none(),
          "The shaped body posed: rotations [J, 3] axis-angle or [J, 4] quaternions (w, x, y, z), each relative to "
          "the rest and in the parent's frame; translation [3] moves the root.")
      .def("__repr__", [](const Body& b) {
        return "tstn.Body(\"" + b.spec + "\"" + (b.decimate ? ", decimate=" + std::to_string(b.decimate) : "") + ": " +
               std::to_string(b.model->num_vertices()) + " vertices, " + std::to_string(b.model->skeleton().size()) +
               " joints)";
      });

  m.def(
      "load_motion",
      [](const std::filesystem::path& source_path, const py::object& body_arg, const py::object& beta, double fps,
         double seconds,
         double speed, int max_frames, int first_frame, bool keep_reference_frame,
         const std::optional<std::string>& joint_map, double bvh_unit) {
        const std::string source = source_path.string();
        geometry::MotionSourceOptions options;
        options.fps = fps;
        options.seconds = seconds;
        options.speed = speed;
        options.max_frames = max_frames;
        options.first_frame = first_frame;
        options.keep_reference_frame = keep_reference_frame;
        options.bvh_unit = bvh_unit;
        if (joint_map) options.joint_map = geometry::read_joint_map(*joint_map);
        std::optional<Body> body;
        auto get_body = [&]() -> const geometry::BodyModel& {
          if (!body) body = body_from(body_arg);  // a mesh sequence needs none
          return *body->model;
        };
        const Eigen::VectorXd b = beta_from(beta, "beta");
        return interruptible(py::none(), [&](const Report&) {
          return geometry::load_motion_sequence(source, get_body, b, options);
        });
      },
      py::arg("source"), py::arg("body") = py::none(), py::arg("beta") = py::none(), py::kw_only(),
      py::arg("fps") = 30.0, py::arg("seconds") = 2.0, py::arg("speed") = 1.0, py::arg("max_frames") = 0,
      py::arg("first_frame") = 0, py::arg("keep_reference_frame") = false,
      py::arg("joint_map") = std::optional<std::string>(), py::arg("bvh_unit") = 0.0,
      "A motion as a sequence: a clip (walk, run, ...), random:SEED, a .bvh or AMASS .npz posed on the body with "
      "shape beta, or a mesh sequence read as it is.");
}

void define_metrics(py::module_& m) {
  m.def("rmsd", &rmsd, py::arg("a"), py::arg("b"),
        "Root-mean-square vertex distance (metres) of two meshes, or per frame of two sequences.");
  m.def("vertex_hausdorff", &vertex_hausdorff, py::arg("a"), py::arg("b"), "Exact Hausdorff distance of the vertex sets.");
  m.def("surface_hausdorff", &surface_hausdorff, py::arg("a"), py::arg("b"), py::arg("error_bound") = 1e-4,
        "Hausdorff distance of the surfaces, within error_bound metres.");
  m.def("velocity_error", &velocity_error, py::arg("truth"), py::arg("prediction"), py::arg("still_threshold") = 1e-4);
  m.def("edge_error", &edge_error, py::arg("reference"), py::arg("prediction"),
        "Mean and worst |length / reference length - 1| over the reference's edges.");
  m.def("contact_score", &contact_score, py::arg("truth"), py::arg("prediction"), py::arg("body"),
        py::arg("epsilon") = 0.01, py::arg("max_depth") = 0.03);
  const std::optional<double> unchecked;
  m.def("compare", &compare, py::arg("a"), py::arg("b"), py::kw_only(), py::arg("max_hausdorff") = unchecked,
        py::arg("max_rmsd") = unchecked, py::arg("max_edge_error") = unchecked,
        "tstn compare's check: the worst frame's Hausdorff, RMSD and edge error, and whether each is within its "
        "bound (within is None when no bound is given: then nothing is checked).");
  m.def("fit", &fit, py::arg("scan"), py::arg("body") = py::none(), py::kw_only(), py::arg("normals") = py::none(),
        py::arg("up") = "auto", py::arg("refine") = true, py::arg("partial_scan") = false, py::arg("scale") = 1.0,
        py::arg("progress") = py::none(),
        "The body's template fitted to a scan (a path, a tstn.Mesh, or a [N, 3] cloud with optional normals).");
}

}  // namespace

void define_core(py::module_& m) {
  m.attr("__version__") = std::string(tstn::version());
  create_error_types(m);
  register_error_translator(m);
  define_mesh(m);
  define_io(m);
  define_body(m);
  define_metrics(m);
  // Shown as tstn.Mesh, where users find them, not tstn._core.Mesh.
  for (const char* name : {"Mesh", "Sequence", "Body", "Error", "InvalidInput", "IoError", "ModelError"}) {
    m.attr(name).attr("__module__") = "tstn";
  }
}

}  // namespace tstn::python
