// Loading a command's mesh-or-sequence argument the same way in every command.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/fitting/fit_template.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"

namespace tstn::cli {

struct LoadedInput {
  std::string source;
  std::optional<geometry::MeshFile> mesh;          // set for a single mesh file
  std::optional<geometry::SequenceFile> sequence;  // set for a folder, pattern or list

  const geometry::Faces& faces() const { return mesh ? mesh->mesh.F : sequence->sequence.F; }
};

// A folder, a frame pattern or a list file is read as a sequence; a .obj/.ply/.off file as a mesh.
LoadedInput load_input(const std::string& source, const geometry::SequenceReadOptions& options);

// The commands' default --body (geometry/bodies/load_body_model.h).
using geometry::kDefaultBody;

// --body (default kDefaultBody), --decimate and --beta, as the commands that build a body share them.
void add_body_options(boost::program_options::options_description& options);
geometry::BodyModel::Ptr body_from(const boost::program_options::variables_map& vm);

// --floor model|zero (docs/conventions.md, The floor): where a mesh made from a body stands. The
// height to add to every vertex of meshes made from `rest` (the shaped body at rest): 0 for
// `model`, the body model's own frame; minus the rest's lowest y for `zero`, which stands it on
// y = 0 (validate_options refuses another value before any work).
void add_floor_option(boost::program_options::options_description& options);
double floor_shift(const boost::program_options::variables_map& vm, const geometry::Vertices& rest);
// --scan-scale, --up and --no-refine, as `fit` and `transfer --fit` share them.
void add_fit_options(boost::program_options::options_description& options);
geometry::ScanReadOptions scan_read_options_from(const boost::program_options::variables_map& vm);
geometry::FitTemplateOptions fit_options_from(const boost::program_options::variables_map& vm);
// fit_template with those options, its stages shown as progress on `err` (silent below info).
geometry::FitTemplateResult fit_with_progress(const geometry::BodyModel& body, const geometry::Scan& scan,
                                              const boost::program_options::variables_map& vm, std::ostream& err);
// "auto" (zero), "x", "-z", ... or "X,Y,Z" to the scan's up direction. Throws po::error.
Eigen::Vector3d up_from(const std::string& text);

// "B0,B1,..." to beta; an empty text is the mean shape.
Eigen::VectorXd beta_from(const std::string& text);

// The comma-separated subject numbers of option `name` ("6,131"). Throws po::error naming the option.
std::vector<int> subjects_from(const boost::program_options::variables_map& vm, const char* name);

// The checks every command's options get after parsing and before any work, so that a value no
// command can use is a bad argument (exit 2) rather than a failure after work: rates, lengths and
// speeds positive and finite; counts of threads, vertices and frames 0 or more; image sizes
// positive; a device that reads cpu, auto, cuda or cuda:N; a body description of a known form; shape
// parameters that parse. Throws po::error naming the option and what it takes.
void validate_options(const boost::program_options::variables_map& vm);

// Refuses (po::error, exit 2) outputs that name an input or each other: `fit --scan S --out S`
// once replaced the scan by the fitted mesh and then by the report. The options are those given
// among `inputs` and `outputs`; two paths are the same when they resolve to one file.
void require_distinct_files(const boost::program_options::variables_map& vm, const std::vector<const char*>& inputs,
                            const std::vector<const char*>& outputs);

}  // namespace tstn::cli
