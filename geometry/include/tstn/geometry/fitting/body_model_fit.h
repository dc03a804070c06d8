// Fitting a body model to a scan: its shape parameters, every joint's rotation and a similarity
// placement, through the model's linear blend skinning, against a robust symmetric
// point-to-surface distance (template vertices to the scan, and scan points to the template, each a
// point-to-plane term plus a tenth of point-to-point). Correspondences are refreshed every
// iteration, weighted by Welsch's function with a scale from their median distance, and each
// iteration takes one Levenberg-Marquardt step on a finite-difference Jacobian.
// Limits: pose blend shapes (SMPL) are left out of the optimisation; the final vertices have them.
#pragma once

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/fitting/similarity.h"
#include "tstn/geometry/fitting/surface_search.h"

namespace tstn::geometry {

struct BodyFitOptions {
  int iterations = 60;          // steps, each with fresh correspondences
  int rigid_iterations = 6;     // of which the first ones move only the placement
  bool fit_shape = true;
  bool fit_pose = true;
  bool search_limbs = true;     // after the placement steps, a discrete search of the limbs'
                                // directions (limb_search.h) before the local steps
  // The priors only steady what the scan does not decide (a limb's twist about its bone): the data
  // term is a mean squared distance, about 1e-5 m^2 once fitted, so a prior near it would hold the
  // pose at rest.
  double shape_prior = 1e-8;    // weight of |beta|^2 against the mean squared distance (m^2)
  double pose_prior = 1e-8;     // weight of each joint's squared rotation angle (rad^2)
  // Feet, toes, hands and fingers: few vertices follow them, so the data barely holds their twist
  // and a loose prior lets them fold (a toe turned 160 degrees, a thumb 100, were seen).
  double extremity_prior = 1e-5;
  // The placement's scale trades against shape parameters that set the size (height): a prior on
  // its logarithm lets the body's own parameters explain the size where they can.
  double scale_prior = 1e-4;
  int template_samples = 3000;  // template vertices paired with the scan
  int scan_samples = 3000;      // scan points paired with the template
  double min_sigma = 0.005;     // metres: the floor of the robust scale
  double start_sigma = 0.15;    // metres: the robust scale's floor at the first step, shrinking by
  double sigma_decay = 0.8;     // this factor a step down to min_sigma (graduated non-convexity)
  double max_normal_angle = 70; // degrees
};

struct BodyFitStart {
  Similarity placement;         // template (model space) to scan
  Eigen::VectorXd beta;         // empty: the mean shape
  Pose pose;                    // empty: the rest pose. The root's rotation is kept as given.
};

struct BodyFit {
  Similarity placement;
  Eigen::VectorXd beta;         // num_shape_parameters() entries
  Pose pose;                    // translation zero: the placement holds it
  Vertices vertices;            // #V: placement applied to body.posed_vertices(beta, pose)
  double score = 0.0;           // mean symmetric distance of the best 90 % of pairs, metres
  int iterations = 0;           // steps taken
};

BodyFit fit_body_model(const BodyModel& body, const Scan& scan, const SurfaceSearch& search, const BodyFitStart& start,
                       const BodyFitOptions& options = {});

// The score of BodyFit for any placed template: mean distance of the best 90 % of symmetric pairs
// (up to `samples` each way).
double symmetric_fit_score(const Mesh& placed, const Scan& scan, const SurfaceSearch& search, int samples = 3000);

}  // namespace tstn::geometry
