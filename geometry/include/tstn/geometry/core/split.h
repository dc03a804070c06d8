// The two sides of every experiment: training and validation. Datasets, training examples and the
// evaluation protocol all speak this one enum.
#pragma once

namespace tstn::geometry {

enum class Split { kTrain, kValidation };

// "train" or "validation", as the dataset manifest writes it.
const char* split_name(Split split);

}  // namespace tstn::geometry
