#include "tstn/geometry/core/split.h"

namespace tstn::geometry {

const char* split_name(Split split) { return split == Split::kTrain ? "train" : "validation"; }

}  // namespace tstn::geometry
