// The plan of a small procedural dataset, as tests generate one: `frames` frames of each motion,
// without soft-tissue dynamics unless a test turns them on.
#pragma once

#include <string>
#include <vector>

#include "tstn/geometry/dataset/dataset.h"

namespace tstn::test {

inline geometry::DatasetPlanOptions small_plan(int train, int validation, std::vector<std::string> motions, int frames,
                                               const std::string& body = "procedural:600") {
  geometry::DatasetPlanOptions plan;
  plan.body = body;
  plan.train_identities = train;
  plan.validation_identities = validation;
  plan.motions = std::move(motions);
  plan.frames_per_motion = frames;
  plan.dynamics = false;
  return plan;
}

}  // namespace tstn::test
