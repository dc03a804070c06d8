// Placing the body template on a scan without landmarks: the principal axes of both give candidate
// turns (every proper signed permutation of the axes, or turns about a given up direction), the
// height along the candidate's up axis gives the scale, and a short similarity ICP (Umeyama's
// closed form on symmetric nearest-point pairs) refines and scores each. The best is kept together
// with the best that faces the other way, because a body's front and back are alike at this scale.
#pragma once

#include <vector>

#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/fitting/similarity.h"

namespace tstn::geometry {

struct InitialAlignmentOptions {
  // The scan's up direction. Zero: any principal axis may be up (24 candidate turns). Given: 8
  // turns about it.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  int samples = 800;     // points of the template and of the scan used
  int iterations = 20;   // ICP iterations per candidate
};

struct AlignmentCandidate {
  Similarity transform;  // template (rest, Y up, +Z forward) to scan
  double score = 0.0;    // mean symmetric nearest-point distance of the best 90 % of pairs, metres
};

struct InitialAlignment {
  AlignmentCandidate best;
  AlignmentCandidate other_facing;  // best turned half about its up axis, then refined
  int candidates = 0;               // how many were tried
};

// template_vertices  #V by 3, the body at rest. Throws tstn::InvalidInput when up is not finite.
InitialAlignment initial_alignment(const Vertices& template_vertices, const Scan& scan,
                                   const InitialAlignmentOptions& options = {});

}  // namespace tstn::geometry
