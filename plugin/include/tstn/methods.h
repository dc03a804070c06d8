// The registry of shape-transfer methods: each is created by name, with one options struct for
// all. "tstn" is the temporal network (the shipped model by default), "npt" the single-frame
// network baseline (a model trained with --window 1 --temporal none), "dt" deformation transfer
// and "cpst" contact-preserving transfer (geometry/deformation_transfer.h and
// contact_preserving_transfer.h).
#pragma once

#include <string>
#include <vector>

#include "tstn/deformation_transfer.h"
#include "tstn/geometry/contact_preserving_transfer.h"

namespace tstn {

struct MethodOptions {
  std::string model;            // tstn, npt: checkpoint file (tstn: empty means the shipped model)
  std::string device = "cpu";   // tstn, npt: cpu, cuda, cuda:N or auto
  int stride = 0;               // tstn, npt: frames between windows (0: half a window)
  // cpst: the template's body parts (BodyModel::part_labels and the skeleton's parents).
  std::vector<int> part_labels;
  std::vector<int> part_parents;
  geometry::ContactPreservingOptions cpst;
};

// The known names, in registry order.
std::vector<std::string> method_names();

// Creates a method. Throws tstn::InvalidInput for an unknown name, listing the known ones.
DeformationTransfer::Ptr create_method(const std::string& name, const MethodOptions& options = {});

// "name" or "name:model-file" (as `tstn evaluate` takes methods): the name, and the model in
// options.model when given.
DeformationTransfer::Ptr create_method_from_spec(const std::string& spec, MethodOptions options = {});

}  // namespace tstn
