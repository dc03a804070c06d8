// The rig a skinned generator (NetworkOptions::output = skinned) poses its identities with, taken
// from the body model that made the data: its skeleton, its skinning weights, a joint regressor
// fitted to it (tstn/geometry/bodies/joint_regressor.h) and its mean-shape rest.
#pragma once

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/network/model/skinning_rig.h"

namespace tstn::network {

SkinningRig body_rig(const geometry::BodyModel& body);

// The rig of the body a dataset was generated with (its manifest's body and decimation). Throws
// what loading that body throws, and tstn::InvalidInput when its template differs from the
// dataset's (vertex count or faces).
SkinningRig dataset_rig(const geometry::DatasetReader& reader);

}  // namespace tstn::network
