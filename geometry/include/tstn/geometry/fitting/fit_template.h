// Fitting a body's template to a scan of any topology, so that every method can take the scan as an
// identity: initial alignment without landmarks, both facings given a short body-model fit, the
// better one fitted fully (shape and pose through the skinning), then non-rigid ICP, then a report.
// The result is the template in its own vertex order on the scan, and the same identity at rest.
#pragma once

#include <functional>
#include <string>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/fitting/body_model_fit.h"
#include "tstn/geometry/fitting/fit_report.h"
#include "tstn/geometry/fitting/initial_alignment.h"
#include "tstn/geometry/fitting/nonrigid_icp.h"
#include "tstn/geometry/fitting/scan.h"

namespace tstn::geometry {

struct FitTemplateOptions {
  InitialAlignmentOptions alignment;
  BodyFitOptions body;
  int facing_iterations = 10;   // body-fit steps each facing gets before the better one goes on
  bool refine = true;           // run non-rigid ICP after the body-model fit
  NonrigidIcpOptions refinement;
  FitReportOptions report;
  // Called after each of the fit's kFitStages stages with the stages done and the one that ended
  // ("initial alignment", "facing 1", "facing 2", "body fit", "refinement", "report"); may be empty.
  std::function<void(int done, int total, const std::string& stage)> progress;
};

inline constexpr int kFitStages = 6;

struct FitTemplateSeconds {
  double alignment = 0.0, body = 0.0, refinement = 0.0, report = 0.0, total = 0.0;
};

struct FitTemplateResult {
  Mesh fitted;          // the template (body.faces(), its vertex order) on the scan, scan coordinates
  Mesh body_fit;        // the same after the body-model fit, before non-rigid ICP
  Mesh rest;            // the fitted identity at rest in the body's own frame: fitted, with the pose,
                        // turn and position undone but the size kept (what dt and cpst take)
  Eigen::VectorXd beta;
  Pose pose;
  Similarity placement;  // model space to scan
  FitReport report;
  FitTemplateSeconds seconds;
  int body_iterations = 0;
  int refinement_iterations = 0;
};

// Throws tstn::InvalidInput, naming the scan, for fewer than 30 points, and for a scan whose size is
// not a body's in metres (more than 3 times larger or smaller than the template): the hint gives the
// scale that would bring it to metres. A fit that does not explain the scan comes back with
// report.poor set and report.problem saying why.
FitTemplateResult fit_template(const BodyModel& body, const Scan& scan, const FitTemplateOptions& options = {});

// The template at rest from posed, placed vertices: each vertex's blended skinning transform and
// the placement's turn and position inverted, its scale kept (the rest mesh is scale times the
// body's). posed  #V by 3 in scan coordinates.
Vertices unpose(const BodyModel& body, const Eigen::VectorXd& beta, const Pose& pose, const Similarity& placement,
                const Vertices& posed);

}  // namespace tstn::geometry
