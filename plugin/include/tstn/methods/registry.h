// The registry of shape-transfer methods (docs/design.md, Plugin interface): each is created by name
// with one options struct for all, and each entry carries the metadata that callers need, so that
// no caller compares method names. "tstn" is the temporal network (the shipped model by default),
// "npt" the single-frame network baseline (a model trained with --window 1 --temporal none), "dt"
// deformation transfer and "cpst" contact-preserving transfer
// (tstn/geometry/baselines/deformation_transfer.h and contact_preserving_transfer.h); "pose-copy"
// and "identity-copy" are the yardsticks, each input copied unchanged: a learned method that does
// not beat pose-copy has learnt nothing.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tstn/geometry/baselines/contact_preserving_transfer.h"
#include "tstn/geometry/bodies/body_model.h"
#include "tstn/methods/transfer_method.h"

namespace tstn {

struct MethodOptions {
  std::string model;            // networks: checkpoint file (tstn: empty means the shipped model)
  std::string device = "cpu";   // networks: cpu, cuda, cuda:N or auto
  int stride = 0;               // networks: frames between windows (0: half a window)
  // networks: the correction low-passed over frames (InferenceOptions); unset: the model's default
  // (network::default_smoothing), none for an identity of another vertex count than the motion's.
  std::optional<double> smoothing;
  bool per_frame_rest = false;  // carry_source networks: the source's rest from each frame, not the motion
  // carry_source networks: estimate the source's rest even where one is given (set_source_rest).
  bool estimate_source_rest = false;
  // needs_body_parts: the template's body parts (BodyModel::part_labels and the skeleton's parents).
  std::vector<int> part_labels;
  std::vector<int> part_parents;
  geometry::ContactPreservingOptions cpst;
};

// What a registered method is and needs.
struct MethodInfo {
  std::string name;              // the registry name
  std::string summary;           // one line, for --help and listings
  bool is_network = false;       // a learned model: takes MethodOptions::model, device, stride and smoothing
  bool has_default_model = false;  // is_network: the shipped model serves when no model is given
  bool needs_body_parts = false; // MethodOptions::part_labels and part_parents must be set
  bool needs_source_rest = false;  // set_source_rest() before transfer()
  bool needs_rest_identity = false;  // the identity must be at rest (else: any pose)
  bool in_default_table = false; // evaluated by `tstn evaluate` when no method is named
  bool is_yardstick = false;     // copies an input unchanged; added to every table of evaluate_methods
};

// Every registered method, in registry order.
const std::vector<MethodInfo>& registered_methods();
// The known names, in registry order.
std::vector<std::string> method_names();
// "tstn, npt, dt, cpst": the names for messages.
std::string method_name_list();
// The entry of `name`. Throws tstn::InvalidInput for an unknown name, listing the known ones.
const MethodInfo& method_info(const std::string& name);

// Sets up the CPU runtime that the network methods run on (network::configure_cpu_runtime: `threads`
// intra-op threads, 0 for one per core, one OpenBLAS thread, freed memory kept in the process) and
// returns the thread count. A build without the network (network_unavailable.cpp) sets nothing and
// returns 1.
int configure_network_runtime(int threads);

// Creates a method. Throws tstn::InvalidInput for an unknown name, listing the known ones.
TransferMethod::Ptr create_method(const std::string& name, const MethodOptions& options = {});

// `name` set up for a transfer on a body's template, as `tstn transfer` and the Python module set one
// up: the body's parts when the method needs them (MethodInfo::needs_body_parts), then the source's
// rest mesh when it needs one (`source_rest` when given, else the body's rest with `source_beta`); a
// method that only uses one (TransferMethod::uses_source_rest) gets `source_rest` when given, else
// the body's rest with `source_beta` when the motion was posed on that body. `source_rest_file`,
// where `source_rest` came from, is named by the transfer's error when it does not fit the motion.
// `body(why)` gives the body and is called only when one is needed; `why` ("dt needs the source's
// rest mesh (--source-rest MESH)") is for its error. `source_rest_option` names how a caller gives
// the rest mesh, for that message. Throws what create_method and `body` throw.
using BodyFor = std::function<const geometry::BodyModel&(const std::string& why)>;
TransferMethod::Ptr create_method_on_body(const std::string& name, MethodOptions options, const BodyFor& body,
                                          const std::optional<geometry::Mesh>& source_rest,
                                          const Eigen::VectorXd& source_beta, const std::string& source_rest_option,
                                          bool motion_posed_on_body = false, const std::string& source_rest_file = {});

// "name" or "name:model-file" (as `tstn evaluate` takes methods): the name, and the model in
// options.model when given.
TransferMethod::Ptr create_method_from_spec(const std::string& spec, MethodOptions options = {});

}  // namespace tstn
