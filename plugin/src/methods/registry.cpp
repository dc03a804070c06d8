#include "tstn/methods/registry.h"

#include <chrono>
#include <functional>
#include <string>

#include "tstn/geometry/baselines/deformation_transfer.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/timing.h"
#include "tstn/geometry/mesh/centroid.h"
#include "network_method.h"

namespace tstn {
namespace {

using geometry::seconds_since;

// What deformation transfer and its contact-preserving extension share: the source rest mesh, and
// a system factorised per identity and reused while the identity stays the same.
template <typename Solver>
class OptimisationMethod : public TransferMethod {
 protected:
  explicit OptimisationMethod(std::string name) : TransferMethod(std::move(name)) {}

  bool needs_source_rest() const override { return true; }
  bool needs_rest_identity() const override { return true; }
  // Nothing to load: the factorisation needs the identity, so it happens at its first transfer
  // (and is timed as preparation there).
  void do_prepare() override {}
  void source_rest_changed() override { solver_.reset(); }

  virtual void check_ready() const {}
  virtual std::unique_ptr<Solver> make_solver(const geometry::Mesh& source_rest, const geometry::Vertices& target_rest) = 0;
  virtual geometry::Vertices solve(const Solver& solver, const geometry::Vertices& pose) = 0;

  geometry::MeshSequence do_transfer(const geometry::Mesh& identity, const geometry::MeshSequence& motion,
                                     TransferTimings& timings) override {
    if (!source_rest()) {
      throw InvalidInput(name() + " needs the source body's rest mesh", {},
                         "call set_source_rest() (tstn transfer: --source-rest MESH)");
    }
    check_ready();
    const geometry::Mesh& rest = *source_rest();  // of the motion's topology: TransferMethod::transfer checked
    if (!solver_ || cached_identity_.rows() != identity.V.rows() || cached_identity_ != identity.V) {
      const auto start = std::chrono::steady_clock::now();
      solver_ = make_solver(rest, identity.V);
      cached_identity_ = identity.V;
      timings.prepare_seconds += seconds_since(start);
    }
    geometry::MeshSequence out;
    out.F = rest.F;
    out.fps = motion.fps;
    out.frames.reserve(motion.frames.size());
    for (const auto& frame : motion.frames) {
      const auto start = std::chrono::steady_clock::now();
      out.frames.push_back(solve(*solver_, frame));
      timings.frame_seconds.push_back(seconds_since(start));
      report_progress(out.frames.size(), motion.frames.size());
    }
    return out;
  }

 private:
  std::unique_ptr<Solver> solver_;
  geometry::Vertices cached_identity_;
};

class DeformationTransferMethod final : public OptimisationMethod<geometry::DeformationTransferSolver> {
 public:
  DeformationTransferMethod() : OptimisationMethod("dt") {}

 protected:
  std::unique_ptr<geometry::DeformationTransferSolver> make_solver(const geometry::Mesh& source_rest,
                                                                   const geometry::Vertices& target_rest) override {
    return std::make_unique<geometry::DeformationTransferSolver>(source_rest, target_rest);
  }
  geometry::Vertices solve(const geometry::DeformationTransferSolver& solver, const geometry::Vertices& pose) override {
    return solver.transfer(pose);
  }
};

class ContactPreservingMethod final : public OptimisationMethod<geometry::ContactPreservingTransfer> {
 public:
  explicit ContactPreservingMethod(const MethodOptions& options) : OptimisationMethod("cpst"), options_(options) {}

 protected:
  void check_ready() const override {
    if (options_.part_labels.empty() || options_.part_parents.empty()) {
      throw InvalidInput("cpst needs the template's body parts", {},
                         "set MethodOptions::part_labels and part_parents (BodyModel::part_labels, Skeleton::parents)");
    }
  }
  std::unique_ptr<geometry::ContactPreservingTransfer> make_solver(const geometry::Mesh& source_rest,
                                                                   const geometry::Vertices& target_rest) override {
    geometry::BodyParts parts(options_.part_labels, options_.part_parents, source_rest.F);
    return std::make_unique<geometry::ContactPreservingTransfer>(source_rest, target_rest, std::move(parts), options_.cpst);
  }
  geometry::Vertices solve(const geometry::ContactPreservingTransfer& solver, const geometry::Vertices& pose) override {
    return solver.transfer(pose).V;
  }

 private:
  MethodOptions options_;
};

// The yardsticks: what copying one input unchanged scores. Both start on the identity's centroid
// and follow the motion's centroid from there.
class CopyMethod final : public TransferMethod {
 public:
  // copy_pose: the motion's frames themselves (pose-copy); else the identity as given (identity-copy).
  explicit CopyMethod(bool copy_pose) : TransferMethod(copy_pose ? "pose-copy" : "identity-copy"), copy_pose_(copy_pose) {}

 protected:
  bool needs_rest_identity() const override { return !copy_pose_; }
  void do_prepare() override {}
  bool accepts_other_topology() const override { return !copy_pose_; }
  geometry::MeshSequence do_transfer(const geometry::Mesh& identity, const geometry::MeshSequence& motion,
                                     TransferTimings& timings) override {
    geometry::MeshSequence out;
    out.F = copy_pose_ ? (motion.F.rows() > 0 ? motion.F : identity.F) : identity.F;
    out.fps = motion.fps;
    const Eigen::RowVector3d start = geometry::centroid(motion.frames.front());
    const Eigen::RowVector3d placed = geometry::centroid(identity.V);
    for (const auto& frame : motion.frames) {
      const auto t0 = std::chrono::steady_clock::now();
      const Eigen::RowVector3d shift = copy_pose_ ? Eigen::RowVector3d(placed - start)
                                                  : Eigen::RowVector3d(geometry::centroid(frame) - start);
      out.frames.push_back((copy_pose_ ? frame : identity.V).rowwise() + shift);
      timings.frame_seconds.push_back(seconds_since(t0));
    }
    report_progress(out.frames.size(), motion.frames.size());
    return out;
  }

 private:
  bool copy_pose_;
};

// A registry entry: the metadata and the factory.
struct Entry {
  MethodInfo info;
  std::function<TransferMethod::Ptr(const MethodOptions&)> make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = [] {
    MethodInfo tstn{"tstn", "the Temporal Shape Transfer Network (the shipped model by default)"};
    tstn.is_network = tstn.has_default_model = tstn.in_default_table = true;
    MethodInfo npt{"npt", "the single-frame network baseline (a model trained with --window 1 --temporal none)"};
    npt.is_network = true;
    MethodInfo dt{"dt", "deformation transfer (Sumner and Popovic 2004)"};
    dt.needs_source_rest = dt.needs_rest_identity = dt.in_default_table = true;
    MethodInfo cpst{"cpst", "contact-preserving transfer: deformation transfer that keeps the source's contacts"};
    cpst.needs_source_rest = cpst.needs_rest_identity = cpst.needs_body_parts = cpst.in_default_table = true;
    MethodInfo pose_copy{"pose-copy", "yardstick: the motion's frames unchanged, moved onto the identity's centroid"};
    pose_copy.in_default_table = pose_copy.is_yardstick = true;
    MethodInfo identity_copy{"identity-copy", "yardstick: the identity unchanged, following the motion's centroid"};
    identity_copy.needs_rest_identity = identity_copy.in_default_table = identity_copy.is_yardstick = true;
    return std::vector<Entry>{
        {tstn, [](const MethodOptions& o) { return internal::make_network_method(false, o); }},
        {npt, [](const MethodOptions& o) { return internal::make_network_method(true, o); }},
        {dt, [](const MethodOptions&) -> TransferMethod::Ptr { return std::make_unique<DeformationTransferMethod>(); }},
        {cpst, [](const MethodOptions& o) -> TransferMethod::Ptr { return std::make_unique<ContactPreservingMethod>(o); }},
        {pose_copy, [](const MethodOptions&) -> TransferMethod::Ptr { return std::make_unique<CopyMethod>(true); }},
        {identity_copy, [](const MethodOptions&) -> TransferMethod::Ptr { return std::make_unique<CopyMethod>(false); }},
    };
  }();
  return all;
}

const Entry& entry(const std::string& name) {
  for (const auto& e : entries()) {
    if (e.info.name == name) return e;
  }
  throw InvalidInput("unknown method \"" + name + "\"", {}, "the known methods are " + method_name_list());
}

}  // namespace

const std::vector<MethodInfo>& registered_methods() {
  static const std::vector<MethodInfo> all = [] {
    std::vector<MethodInfo> infos;
    for (const auto& e : entries()) infos.push_back(e.info);
    return infos;
  }();
  return all;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& m : registered_methods()) names.push_back(m.name);
  return names;
}

std::string method_name_list() {
  std::string known;
  for (const auto& n : method_names()) known += (known.empty() ? "" : ", ") + n;
  return known;
}

const MethodInfo& method_info(const std::string& name) { return entry(name).info; }

TransferMethod::Ptr create_method(const std::string& name, const MethodOptions& options) {
  return entry(name).make(options);
}

TransferMethod::Ptr create_method_on_body(const std::string& name, MethodOptions options, const BodyFor& body,
                                          const std::optional<geometry::Mesh>& source_rest,
                                          const Eigen::VectorXd& source_beta, const std::string& source_rest_option,
                                          bool motion_posed_on_body, const std::string& source_rest_file) {
  if (method_info(name).needs_body_parts) {
    const geometry::BodyModel& b = body(name + " needs the body's parts");
    options.part_labels = b.part_labels();
    options.part_parents = b.skeleton().parents;
  }
  TransferMethod::Ptr method = create_method(name, options);
  if (method->needs_source_rest()) {
    if (source_rest) {
      method->set_source_rest(*source_rest, source_rest_file);
    } else {
      method->set_source_rest(body(name + " needs the source's rest mesh (" + source_rest_option + ")").rest_mesh(source_beta));
    }
  } else if (method->uses_source_rest()) {
    if (source_rest) {
      method->set_source_rest(*source_rest, source_rest_file);
    } else if (motion_posed_on_body) {
      method->set_source_rest(body("the source's rest").rest_mesh(source_beta));  // known exactly
    }
  }
  return method;
}

TransferMethod::Ptr create_method_from_spec(const std::string& spec, MethodOptions options) {
  const auto colon = spec.find(':');
  if (colon != std::string::npos) options.model = spec.substr(colon + 1);
  return create_method(spec.substr(0, colon), options);
}

}  // namespace tstn
