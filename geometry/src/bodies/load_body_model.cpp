#include "tstn/geometry/bodies/load_body_model.h"

#include <vector>

#include "tstn/geometry/bodies/makehuman_body.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/bodies/smpl_body.h"
#include "tstn/geometry/bodies/template_decimation.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry {

namespace {
BodyModel::Ptr load_full_body_model(const std::string& spec);
}  // namespace

BodyModel::Ptr load_body_model(const std::string& spec, int decimate_to) {
  BodyModel::Ptr body = load_full_body_model(spec);
  if (decimate_to <= 0) return body;
  return std::make_shared<DecimatedBody>(body, decimate_to);
}

namespace {

struct BodySpec {
  std::string kind, arg;
  int vertices = ProceduralBodyOptions{}.target_vertices;
};

BodySpec parse_body_spec(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  BodySpec b{spec.substr(0, colon), colon == std::string::npos ? "" : spec.substr(colon + 1)};
  if (b.kind == "procedural") {
    if (!b.arg.empty() && !internal::parse_int(b.arg, b.vertices)) {
      throw InvalidInput("body '" + spec + "': '" + b.arg + "' is not a vertex count", {}, "write procedural or procedural:3000");
    }
    if (b.vertices < 500 || b.vertices > 15000) {
      throw InvalidInput("body '" + spec + "': the procedural body has 500 to 15000 vertices, not " + std::to_string(b.vertices),
                         {}, "write procedural:3000, say");
    }
  } else if (b.kind == "makehuman" || b.kind == "smpl") {
    if (b.arg.empty()) {
      throw InvalidInput("body '" + spec + "' names no " + (b.kind == "smpl" ? "file" : "folder"), {},
                         b.kind == "smpl" ? "write smpl:FILE.npz" : "write makehuman:FOLDER");
    }
  } else {
    throw InvalidInput("unknown body model '" + spec + "'", {}, "use procedural[:VERTICES], makehuman:FOLDER or smpl:FILE.npz");
  }
  return b;
}

BodyModel::Ptr load_full_body_model(const std::string& spec) {
  const BodySpec b = parse_body_spec(spec);
  if (b.kind == "procedural") {
    ProceduralBodyOptions options;
    options.target_vertices = b.vertices;
    return std::make_shared<ProceduralBody>(options);
  }
  if (b.kind == "makehuman") return std::make_shared<MakeHumanBody>(b.arg);
  return std::make_shared<SmplBody>(b.arg);
}

}  // namespace

void check_body_spec(const std::string& spec) { parse_body_spec(spec); }

Eigen::VectorXd parse_beta(const std::string& text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size() && !text.empty()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::vector<std::string_view> tokens;
    internal::split_tokens(item, tokens);
    double v = 0;
    if (tokens.size() != 1 || !internal::parse_double(tokens[0], v) || !std::isfinite(v)) {
      throw InvalidInput("shape entry " + std::to_string(values.size()) + " ('" + item +
                         "') is not a number", {}, "write beta as comma-separated numbers, e.g. 1,-0.5,0");
    }
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace tstn::geometry
