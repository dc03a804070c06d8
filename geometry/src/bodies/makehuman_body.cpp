#include "tstn/geometry/bodies/makehuman_body.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/io/internal/read_gzip.h"
#include "tstn/geometry/io/mesh_io.h"

namespace fs = std::filesystem;

namespace tstn::geometry {
namespace {

constexpr double kDecimetre = 0.1;  // MakeHuman's unit, in metres

struct Anchor {
  const char* name;
  double value;
};

// Hat-function coefficients of `x` over sorted anchors: at most two are non-zero and they sum to 1.
std::vector<std::pair<std::string, double>> hat(double x, const std::vector<Anchor>& anchors) {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    double c = 0.0;
    if (i > 0 && x >= anchors[i - 1].value && x <= anchors[i].value) {
      c = (x - anchors[i - 1].value) / (anchors[i].value - anchors[i - 1].value);
    } else if (i + 1 < anchors.size() && x >= anchors[i].value && x <= anchors[i + 1].value) {
      c = (anchors[i + 1].value - x) / (anchors[i + 1].value - anchors[i].value);
    }
    if (i > 0 && x == anchors[i].value) c = 1.0;  // exactly on an anchor
    if (c > 0) out.emplace_back(anchors[i].name, c);
  }
  // On an interior anchor both neighbouring intervals claim it; keep one entry per name.
  std::map<std::string, double> merged;
  for (const auto& [n, c] : out) merged[n] = std::max(merged[n], c);
  std::vector<std::pair<std::string, double>> result(merged.begin(), merged.end());
  return result;
}

void check_slider(const char* name, double v) {
  if (!(v >= 0.0 && v <= 1.0)) {
    throw InvalidInput(std::string("the MakeHuman slider ") + name + " must lie in [0, 1], got " +
                       std::to_string(v));
  }
}

struct Target {
  std::vector<int> index;
  std::vector<float> delta;  // 3 per index, decimetres
};

Target parse_target(const fs::path& path, Eigen::Index num_vertices) {
  const std::string text = internal::read_gzip_file(path);
  Target t;
  internal::LineReader reader(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (reader.next(line)) {
    internal::split_tokens(line, tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    int index;
    double d[3];
    if (tokens.size() != 4 || !internal::parse_int(tokens[0], index) ||
        !internal::parse_double(tokens[1], d[0]) || !internal::parse_double(tokens[2], d[1]) ||
        !internal::parse_double(tokens[3], d[2])) {
      throw InvalidInput("expected 'index dx dy dz'", {path.string(), reader.line_number()},
                         "the target file is truncated or garbled");
    }
    if (index < 0 || index >= num_vertices) {
      throw InvalidInput("vertex index " + std::to_string(index) + " is out of range (the base mesh has " +
                             std::to_string(num_vertices) + " vertices)",
                         {path.string(), reader.line_number()});
    }
    if (!std::isfinite(d[0]) || !std::isfinite(d[1]) || !std::isfinite(d[2])) {
      throw InvalidInput("NaN or infinite offset", {path.string(), reader.line_number()});
    }
    t.index.push_back(index);
    for (double v : d) t.delta.push_back(static_cast<float>(v));
  }
  return t;
}

nlohmann::json read_json(const fs::path& path) {
  const std::string text = internal::read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ModelError("malformed JSON: " + std::string(e.what()), {path.string(), internal::line_of_offset(text, e.byte)});
  } catch (const nlohmann::json::exception& e) {  // a number out of range, say
    throw ModelError("malformed JSON: " + std::string(e.what()), {path.string()});
  }
}

// How a joint position is found: the centroid of a set of base-mesh vertices.
struct JointSource {
  std::vector<int> vertices;
};

}  // namespace

std::vector<std::pair<std::string, double>> makehuman_target_weights(const MakeHumanMacro& m) {
  check_slider("gender", m.gender);
  check_slider("age", m.age);
  check_slider("muscle", m.muscle);
  check_slider("weight", m.weight);
  check_slider("height", m.height);
  check_slider("proportions", m.proportions);
  const double race_sum = m.african + m.asian + m.caucasian;
  if (!(m.african >= 0 && m.asian >= 0 && m.caucasian >= 0 && race_sum > 0)) {
    throw InvalidInput("the MakeHuman race values must be non-negative and not all zero");
  }
  const auto gender = hat(m.gender, {{"female", 0.0}, {"male", 1.0}});
  const auto age = hat(m.age, {{"baby", 0.0}, {"child", 0.1875}, {"young", 0.5}, {"old", 1.0}});
  const auto muscle = hat(m.muscle, {{"minmuscle", 0.0}, {"averagemuscle", 0.5}, {"maxmuscle", 1.0}});
  const auto weight = hat(m.weight, {{"minweight", 0.0}, {"averageweight", 0.5}, {"maxweight", 1.0}});
  const std::vector<std::pair<std::string, double>> race = {
      {"african", m.african / race_sum}, {"asian", m.asian / race_sum}, {"caucasian", m.caucasian / race_sum}};

  std::vector<std::pair<std::string, double>> out;
  auto add = [&out](const std::string& file, double w) {
    if (w > 0) out.emplace_back(file, w);
  };
  for (const auto& [g, cg] : gender) {
    for (const auto& [a, ca] : age) {
      for (const auto& [r, cr] : race) add(r + "-" + g + "-" + a + ".target.gz", cr * cg * ca);
      for (const auto& [mu, cm] : muscle) {
        for (const auto& [w, cw] : weight) {
          const std::string stem = g + "-" + a + "-" + mu + "-" + w;
          const double base = cg * ca * cm * cw;
          add("universal-" + stem + ".target.gz", base);
          if (m.height > 0.5) add("height/" + stem + "-maxheight.target.gz", base * (m.height - 0.5) * 2);
          if (m.height < 0.5) add("height/" + stem + "-minheight.target.gz", base * (0.5 - m.height) * 2);
          if (m.proportions > 0.5) {
            add("proportions/" + stem + "-idealproportions.target.gz", base * (m.proportions - 0.5) * 2);
          }
          if (m.proportions < 0.5) {
            add("proportions/" + stem + "-uncommonproportions.target.gz", base * (0.5 - m.proportions) * 2);
          }
        }
      }
    }
  }
  return out;
}

struct MakeHumanBody::Data {
  fs::path folder;
  Vertices base;  // all vertices, metres
  Faces faces;
  Skeleton skeleton;
  std::vector<JointSource> joint_sources;
  SkinWeights weights;
  std::vector<int> labels;
  mutable std::mutex mutex;
  mutable std::map<std::string, std::shared_ptr<const Target>> targets;
  mutable std::pair<Eigen::VectorXd, Vertices> last;  // the most recent beta and its shaped base

  std::shared_ptr<const Target> target(const std::string& relative) const {
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto it = targets.find(relative);
      if (it != targets.end()) return it->second;
    }
    const fs::path path = folder / "targets" / "macrodetails" / relative;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      // MakeHuman has no proportion targets for babies: they carry no weight there.
      if (relative.rfind("proportions/", 0) == 0) return nullptr;
      throw ModelError("the macro target is missing", {path.string()},
                       "the MakeHuman asset folder is incomplete");
    }
    auto t = std::make_shared<const Target>(parse_target(path, base.rows()));
    std::lock_guard<std::mutex> lock(mutex);
    targets.emplace(relative, t);
    return t;
  }

  Vertices shaped(const MakeHumanMacro& macro) const {
    Vertices V = base;
    for (const auto& [file, w] : makehuman_target_weights(macro)) {
      const auto t = target(file);
      if (!t) continue;
      const double s = w * kDecimetre;
      for (std::size_t k = 0; k < t->index.size(); ++k) {
        V(t->index[k], 0) += s * t->delta[3 * k];
        V(t->index[k], 1) += s * t->delta[3 * k + 1];
        V(t->index[k], 2) += s * t->delta[3 * k + 2];
      }
    }
    return V;
  }

  Vertices shaped_for_beta(const Eigen::VectorXd& beta) const {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (last.first.size() == beta.size() && last.first == beta && last.second.rows() > 0) return last.second;
    }
    Vertices V = shaped(macro_from_beta(beta));
    std::lock_guard<std::mutex> lock(mutex);
    last = {beta, V};
    return V;
  }
};

namespace {

constexpr Eigen::Index kBodyVertices = MakeHumanBody::kBodyVertices;

// The body group's triangles of base.obj (vertices 0 to kBodyVertices - 1).
Faces body_faces(const MeshFile& file, const fs::path& obj) {
  const auto body_group = std::find(file.groups.begin(), file.groups.end(), "body");
  if (body_group == file.groups.end()) throw ModelError("base.obj has no 'body' group", {obj.string()});
  const int body_id = static_cast<int>(body_group - file.groups.begin());
  std::vector<Eigen::RowVector3i> tris;
  for (Eigen::Index f = 0; f < file.mesh.F.rows(); ++f) {
    if (file.face_groups[static_cast<std::size_t>(f)] != body_id) continue;
    if (file.mesh.F.row(f).maxCoeff() >= kBodyVertices) {
      throw ModelError("a face of the body group uses a vertex past " + std::to_string(kBodyVertices - 1),
                       {obj.string()}, "this is not the hm08 base mesh");
    }
    tris.emplace_back(file.mesh.F.row(f));
  }
  Faces faces(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t f = 0; f < tris.size(); ++f) faces.row(static_cast<Eigen::Index>(f)) = tris[f];
  return faces;
}

// Vertex sets of the joint-* helper cubes, by group name.
std::map<std::string, std::set<int>> joint_cubes(const MeshFile& file) {
  std::map<std::string, std::set<int>> cubes;
  for (Eigen::Index f = 0; f < file.mesh.F.rows(); ++f) {
    const int g = file.face_groups[static_cast<std::size_t>(f)];
    if (g < 0 || file.groups[static_cast<std::size_t>(g)].rfind("joint-", 0) != 0) continue;
    for (int k = 0; k < 3; ++k) cubes[file.groups[static_cast<std::size_t>(g)]].insert(file.mesh.F(f, k));
  }
  return cubes;
}

// The rig's bones in depth-first order from the root, children by name, each with the vertices
// whose mean is its joint.
void read_rig(const fs::path& rig_path, const std::map<std::string, std::set<int>>& cubes, Eigen::Index vertices,
              Skeleton& skeleton, std::vector<JointSource>& joint_sources) {
  const nlohmann::json rig = read_json(rig_path);
  std::map<std::string, std::vector<std::string>> children;
  std::string root;
  for (auto it = rig.begin(); it != rig.end(); ++it) {
    const std::string parent = it.value().value("parent", "");
    if (parent.empty()) {
      if (!root.empty()) throw ModelError("the rig has two roots, " + root + " and " + it.key(), {rig_path.string()});
      root = it.key();
    } else {
      children[parent].push_back(it.key());
    }
  }
  if (root.empty()) throw ModelError("the rig has no root bone", {rig_path.string()});
  std::function<void(const std::string&, int)> visit = [&](const std::string& bone, int parent) {
    const int id = skeleton.size();
    skeleton.names.push_back(bone);
    skeleton.parents.push_back(parent);
    const nlohmann::json& head = rig.at(bone).at("head");
    JointSource source;
    if (head.value("strategy", "CUBE") == "MEAN") {
      for (int v : head.at("vertex_indices")) source.vertices.push_back(v);
    } else {
      const std::string cube = head.at("cube_name");
      const auto c = cubes.find(cube);
      if (c == cubes.end()) throw ModelError("bone " + bone + " names the joint cube '" + cube + "', which base.obj lacks", {rig_path.string()});
      source.vertices.assign(c->second.begin(), c->second.end());
    }
    for (int v : source.vertices) {
      if (v < 0 || v >= vertices) throw ModelError("bone " + bone + " uses vertex " + std::to_string(v) + ", past the base mesh", {rig_path.string()});
    }
    joint_sources.push_back(std::move(source));
    auto kids = children[bone];
    std::sort(kids.begin(), kids.end());
    for (const auto& k : kids) visit(k, id);
  };
  try {
    visit(root, -1);
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(std::string("unexpected rig layout: ") + e.what(), {rig_path.string()});
  }
  skeleton.validate(rig_path.string());
}

// Skin weights of the body vertices, normalised per vertex.
SkinWeights read_weights(const fs::path& weights_path, const Skeleton& skeleton, Eigen::Index vertices) {
  const nlohmann::json weights = read_json(weights_path);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd total = Eigen::VectorXd::Zero(kBodyVertices);
  try {
    for (auto it = weights.at("weights").begin(); it != weights.at("weights").end(); ++it) {
      const int j = skeleton.find(it.key());
      if (j < 0) throw ModelError("weights name the bone '" + it.key() + "', which the rig lacks", {weights_path.string()});
      for (const auto& pair : it.value()) {
        const int v = pair.at(0);
        const double w = pair.at(1);
        if (v < 0 || v >= vertices) throw ModelError("a weight names vertex " + std::to_string(v) + ", past the base mesh", {weights_path.string()});
        if (v >= kBodyVertices || w <= 0) continue;
        triplets.emplace_back(v, j, w);
        total(v) += w;
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(std::string("unexpected weights layout: ") + e.what(), {weights_path.string()});
  }
  for (Eigen::Index v = 0; v < kBodyVertices; ++v) {
    if (total(v) <= 0) throw ModelError("body vertex " + std::to_string(v) + " has no skin weight", {weights_path.string()});
  }
  for (auto& t : triplets) t = Eigen::Triplet<double>(t.row(), t.col(), t.value() / total(t.row()));
  SkinWeights W(kBodyVertices, skeleton.size());
  W.setFromTriplets(triplets.begin(), triplets.end());
  return W;
}

}  // namespace

MakeHumanBody::MakeHumanBody(const fs::path& folder) : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  d.folder = folder;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError("no such folder", {folder.string()}, "give a MakeHuman/MPFB2 asset folder");
  }
  const fs::path obj = folder / "base.obj";
  const MeshFile file = read_mesh_file(obj);
  d.base = file.mesh.V * kDecimetre;
  d.faces = body_faces(file, obj);
  read_rig(folder / "rigs" / "rig.cmu_mb.json", joint_cubes(file), d.base.rows(), d.skeleton, d.joint_sources);
  d.weights = read_weights(folder / "rigs" / "weights.cmu_mb.json", d.skeleton, d.base.rows());
  d.labels = dominant_joints(d.weights);
}

MakeHumanBody::~MakeHumanBody() = default;

MakeHumanMacro MakeHumanBody::macro_from_beta(const Eigen::VectorXd& beta_in) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(kNumParameters);
  beta.head(std::min<Eigen::Index>(beta_in.size(), kNumParameters)) = beta_in.head(std::min<Eigen::Index>(beta_in.size(), kNumParameters));
  auto slider = [&beta](int i) { return std::clamp(0.5 + beta(i), 0.0, 1.0); };
  MakeHumanMacro m;
  m.gender = slider(kGender);
  m.age = slider(kAge);
  m.muscle = slider(kMuscle);
  m.weight = slider(kWeight);
  m.height = slider(kHeight);
  m.proportions = slider(kProportions);
  m.african = std::max(0.0, 1.0 / 3 + beta(kAfrican));
  m.asian = std::max(0.0, 1.0 / 3 + beta(kAsian));
  m.caucasian = std::max(0.0, 1.0 / 3 + beta(kCaucasian));
  if (m.african + m.asian + m.caucasian <= 0) m.african = m.asian = m.caucasian = 1.0 / 3;
  return m;
}

const Skeleton& MakeHumanBody::skeleton() const { return data_->skeleton; }
const Faces& MakeHumanBody::faces() const { return data_->faces; }
Eigen::Index MakeHumanBody::num_vertices() const { return kBodyVertices; }
const SkinWeights& MakeHumanBody::skin_weights() const { return data_->weights; }
const std::vector<int>& MakeHumanBody::part_labels() const { return data_->labels; }
const Vertices& MakeHumanBody::base_vertices() const { return data_->base; }

std::vector<std::string> MakeHumanBody::shape_parameter_names() const {
  return {"gender", "age", "muscle", "weight", "height", "proportions", "african", "asian", "caucasian"};
}

std::vector<BodyModel::ShapeRange> MakeHumanBody::shape_parameter_ranges() const {
  std::vector<ShapeRange> ranges(kNumParameters, ShapeRange{-0.5, 0.5});
  for (int race : {kAfrican, kAsian, kCaucasian}) {
    ranges[static_cast<std::size_t>(race)] = {-1.0 / 3, std::numeric_limits<double>::infinity()};
  }
  return ranges;
}

Vertices MakeHumanBody::shaped_base(const MakeHumanMacro& macro) const { return data_->shaped(macro); }

Vertices MakeHumanBody::rest_vertices(const Eigen::VectorXd& beta) const {
  check_beta(beta);
  return data_->shaped_for_beta(beta).topRows(kBodyVertices);
}

JointPositions MakeHumanBody::joints(const Eigen::VectorXd& beta) const {
  check_beta(beta);
  const Vertices V = data_->shaped_for_beta(beta);
  JointPositions P(data_->skeleton.size(), 3);
  for (int j = 0; j < data_->skeleton.size(); ++j) {
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    const auto& verts = data_->joint_sources[static_cast<std::size_t>(j)].vertices;
    for (int v : verts) sum += V.row(v);
    P.row(j) = sum / static_cast<double>(verts.size());
  }
  return P;
}

}  // namespace tstn::geometry
