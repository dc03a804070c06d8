// tstn::TransferMethod: the interface every shape-transfer method implements (docs/design.md,
// Plugin interface) - the network ("tstn"), the single-frame network ("npt"), deformation transfer
// ("dt") and contact-preserving transfer ("cpst"). In the style of CGAL's Surface_mesh_deformation
// and PCL's Registration: non-copyable, an explicit prepare() for the expensive set-up, and a
// non-virtual transfer() that validates its input and then calls the method's protected hook.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn {

struct TransferTimings {
  double prepare_seconds = 0.0;        // model loading or factorisation done by this call
  std::vector<double> frame_seconds;   // per output frame (windowed methods share a window's time)
  double total_seconds = 0.0;          // the whole call
};

struct TransferResult {
  geometry::MeshSequence sequence;  // the identity performing the motion, the motion's faces
  TransferTimings timings;
};

class TransferMethod {
 public:
  using Ptr = std::unique_ptr<TransferMethod>;

  virtual ~TransferMethod();
  TransferMethod(const TransferMethod&) = delete;
  TransferMethod& operator=(const TransferMethod&) = delete;

  // The registry name.
  const std::string& name() const { return name_; }

  // Called during transfer() with the work done and the whole: frames for the optimisation methods
  // and the copies, windows for the networks; `done` grows to `total`, which the last call reaches.
  // Called on the calling thread; an exception it throws ends the transfer. Empty: no calls.
  using Progress = std::function<void(std::size_t done, std::size_t total)>;
  void set_progress(Progress progress) { progress_ = std::move(progress); }

  // The source body at rest, in the motion's vertex order. The optimisation methods need it (their
  // deformation gradients are the source's rest-to-pose maps); a carry-source network uses it in
  // place of its own estimate, and the other networks ignore it. `file`, where it came from, is
  // named by transfer()'s error when its vertices or faces are not the motion's.
  void set_source_rest(const geometry::Mesh& rest, std::string file = {});
  virtual bool needs_source_rest() const { return false; }
  // Whether a source rest, where one is known, is used: always where it is needed.
  virtual bool uses_source_rest() const { return needs_source_rest(); }
  // Whether the identity must be given in the source's rest pose (dt, cpst), or may be in any
  // pose (the networks).
  virtual bool needs_rest_identity() const { return false; }

  // Loads the model, or checks the source rest mesh. Called by transfer() when not done yet;
  // call it first to keep the cost out of the first transfer. Throws what the method throws.
  void prepare();
  bool prepared() const { return prepared_; }

  // The identity's shape performing the motion. Checks that the motion has frames, that every
  // frame has the first one's vertex count, that all coordinates are finite, and (unless the method
  // accepts another topology) that the identity has the motion's vertex count and faces, and that
  // a source rest the method uses has the motion's vertices and faces; throws tstn::InvalidInput
  // naming the frame, the source rest's file or the two counts otherwise. Methods then check their own
  // requirements (a model's template size) with the same kind of message.
  TransferResult transfer(const geometry::Mesh& identity, const geometry::MeshSequence& motion);

 protected:
  explicit TransferMethod(std::string name);
  virtual void do_prepare() = 0;
  // Called with validated input; fills timings.frame_seconds with one entry per output frame and
  // adds any set-up it does for this identity (a factorisation) to timings.prepare_seconds.
  virtual geometry::MeshSequence do_transfer(const geometry::Mesh& identity, const geometry::MeshSequence& motion,
                                             TransferTimings& timings) = 0;
  // Whether the identity may have another vertex count and connectivity than the motion.
  virtual bool accepts_other_topology() const { return false; }
  const std::optional<geometry::Mesh>& source_rest() const { return source_rest_; }
  // Drops cached state that depends on the source rest mesh.
  virtual void source_rest_changed() {}
  // For do_transfer: passes the work done to the progress callback, if any.
  void report_progress(std::size_t done, std::size_t total) const {
    if (progress_) progress_(done, total);
  }

 private:
  std::string name_;
  std::optional<geometry::Mesh> source_rest_;
  std::string source_rest_file_;
  Progress progress_;
  bool prepared_ = false;
};

}  // namespace tstn
