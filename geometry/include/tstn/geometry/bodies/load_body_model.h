// Creates a body model from a one-string description, as the command line takes it:
//   procedural[:VERTICES]      the built-in body (default 2000 vertices)
//   makehuman:FOLDER           a MakeHuman/MPFB2 asset folder
//   smpl:FILE.npz              an SMPL-family model in the AMASS layout
#pragma once

#include <string>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry {

// The default body of the commands and of DatasetSpec: the one the default shipped model
// (data/models/tstn-procedural.pt) was trained on, so that a body made, animated, fitted or generated
// with the defaults transfers with that model (issue 31: procedural:2000, whose 1,993 vertices it
// refused, was the default).
inline constexpr const char* kDefaultBody = "procedural:1000";

// decimate_to > 0 wraps the body in a DecimatedBody of that many vertices (at most).
// Throws tstn::InvalidInput for an unknown kind (listing the known ones) and whatever the backend
// throws for its data.
BodyModel::Ptr load_body_model(const std::string& spec, int decimate_to = 0);

// Checks a description's form without loading anything: a known kind, a folder or file named, a
// procedural vertex count in range. Throws tstn::InvalidInput as load_body_model does.
void check_body_spec(const std::string& spec);

// Parses "0.5,-1,2" into beta. Throws tstn::InvalidInput naming the bad entry.
Eigen::VectorXd parse_beta(const std::string& text);

}  // namespace tstn::geometry
