#include "tstn/methods/transfer_method.h"

#include <chrono>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/timing.h"

namespace tstn {
namespace {
// The hint for an identity in another topology: a scan can be fitted first.
constexpr const char* kSameTopology =
    " needs the identity in the motion's topology (the same template); fit the template to it first "
    "(tstn transfer --fit, or tstn::geometry::fit_template)";
}  // namespace

using geometry::seconds_since;

TransferMethod::TransferMethod(std::string name) : name_(std::move(name)) {}
TransferMethod::~TransferMethod() = default;

void TransferMethod::set_source_rest(const geometry::Mesh& rest, std::string file) {
  if (rest.num_vertices() == 0 || rest.num_faces() == 0) {
    throw InvalidInput("the source rest mesh given to " + name_ + " is empty");
  }
  if (!rest.V.allFinite()) throw InvalidInput("the source rest mesh given to " + name_ + " has NaN or infinite coordinates");
  source_rest_ = rest;
  source_rest_file_ = std::move(file);
  source_rest_changed();
}

void TransferMethod::prepare() {
  if (prepared_) return;
  do_prepare();
  prepared_ = true;
}

TransferResult TransferMethod::transfer(const geometry::Mesh& identity, const geometry::MeshSequence& motion) {
  const auto start = std::chrono::steady_clock::now();
  if (motion.num_frames() == 0) throw InvalidInput("the motion has no frames", {}, "give at least one frame");
  const Eigen::Index n = motion.num_vertices();
  for (Eigen::Index t = 0; t < motion.num_frames(); ++t) {
    const auto& V = motion.frames[static_cast<std::size_t>(t)];
    ErrorLocation where;
    where.frame = t;
    if (V.rows() != n) {
      throw InvalidInput("the frame has " + std::to_string(V.rows()) + " vertices, the first frame " + std::to_string(n),
                         where, "every frame of a motion must have the same vertices");
    }
    if (!V.allFinite()) throw InvalidInput("the frame has NaN or infinite coordinates", where);
  }
  if (motion.F.rows() > 0 && (motion.F.minCoeff() < 0 || motion.F.maxCoeff() >= n)) {
    throw InvalidInput("the motion's faces index outside its " + std::to_string(n) + " vertices");
  }
  if (identity.num_vertices() == 0) throw InvalidInput("the identity mesh is empty");
  if (!identity.V.allFinite()) throw InvalidInput("the identity mesh has NaN or infinite coordinates");
  if (!accepts_other_topology()) {
    if (identity.num_vertices() != n) {
      throw InvalidInput("the identity has " + std::to_string(identity.num_vertices()) + " vertices and the motion " +
                             std::to_string(n),
                         {}, name_ + kSameTopology);
    }
    if (identity.F.rows() > 0 && motion.F.rows() > 0 && identity.F != motion.F) {
      throw InvalidInput("the identity's faces differ from the motion's", {}, name_ + kSameTopology);
    }
  }
  TransferResult result;
  if (!prepared_) {
    const auto p = std::chrono::steady_clock::now();
    prepare();
    result.timings.prepare_seconds += seconds_since(p);
  }
  // After prepare(): a network knows whether it uses the rest once its model is loaded.
  if (source_rest_ && uses_source_rest()) {
    ErrorLocation where;
    where.file = source_rest_file_;
    if (source_rest_->num_vertices() != n) {
      throw InvalidInput("the source rest mesh has " + std::to_string(source_rest_->num_vertices()) +
                             " vertices and the motion " + std::to_string(n),
                         where, "give the rest mesh of the body that moves, in the motion's topology");
    }
    if (motion.F.rows() > 0 && (source_rest_->F.rows() != motion.F.rows() || source_rest_->F != motion.F)) {
      throw InvalidInput("the source rest mesh's faces differ from the motion's", where,
                         "give the rest mesh of the body that moves, in the motion's topology");
    }
  }
  result.sequence = do_transfer(identity, motion, result.timings);
  result.timings.total_seconds = seconds_since(start);
  return result;
}

}  // namespace tstn
