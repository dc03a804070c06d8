// The MakeHuman body model on ../shared/data/makehuman (skipped when it is absent).
#include <gtest/gtest.h>

#include <zlib.h>

#include <map>

#include "tstn/geometry/bodies/makehuman_body.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

namespace fs = std::filesystem;

const MakeHumanBody& body(const fs::path& data) {
  static const MakeHumanBody b(data / "makehuman");
  return b;
}

double sum_where(const std::vector<std::pair<std::string, double>>& w, const std::string& prefix) {
  double s = 0;
  for (const auto& [file, weight] : w) {
    if (file.rfind(prefix, 0) == 0) s += weight;
  }
  return s;
}

// An independent reading of a target file, for the oracle below.
std::map<int, Eigen::RowVector3d> read_target(const fs::path& path) {
  std::map<int, Eigen::RowVector3d> out;
  gzFile f = gzopen(path.c_str(), "rb");
  char line[256];
  while (gzgets(f, line, sizeof(line))) {
    int i;
    double x, y, z;
    if (std::sscanf(line, "%d %lf %lf %lf", &i, &x, &y, &z) == 4) out[i] = {x, y, z};
  }
  gzclose(f);
  return out;
}

TEST(MakeHumanWeights, CategoriesSumToOne) {
  for (const MakeHumanMacro& m : {MakeHumanMacro{}, MakeHumanMacro{0.2, 0.3, 0.9, 0.1, 0.8, 0.3, 1, 0, 2},
                                  MakeHumanMacro{1.0, 0.1875, 0.0, 1.0, 0.0, 1.0, 0, 1, 0}}) {
    const auto w = makehuman_target_weights(m);
    EXPECT_NEAR(sum_where(w, "universal-"), 1.0, 1e-12);
    const double race = sum_where(w, "african-") + sum_where(w, "asian-") + sum_where(w, "caucasian-");
    EXPECT_NEAR(race, 1.0, 1e-12);
    EXPECT_NEAR(sum_where(w, "height/"), std::abs(m.height - 0.5) * 2, 1e-12);
    EXPECT_NEAR(sum_where(w, "proportions/"), std::abs(m.proportions - 0.5) * 2, 1e-12);
  }
}

TEST(MakeHumanWeights, NeutralIsTheYoungAverageMix) {
  const auto w = makehuman_target_weights({});
  std::map<std::string, double> by_file(w.begin(), w.end());
  EXPECT_EQ(w.size(), 2u + 6u);
  EXPECT_DOUBLE_EQ(by_file["universal-female-young-averagemuscle-averageweight.target.gz"], 0.5);
  EXPECT_DOUBLE_EQ(by_file["universal-male-young-averagemuscle-averageweight.target.gz"], 0.5);
  EXPECT_NEAR(by_file["asian-male-young.target.gz"], 1.0 / 6, 1e-15);
  // Age 0.3 lies between child (0.1875) and young (0.5).
  MakeHumanMacro m;
  m.age = 0.3;
  double child = 0, young = 0;
  for (const auto& [file, weight] : makehuman_target_weights(m)) {
    if (file == "universal-female-child-averagemuscle-averageweight.target.gz") child = weight;
    if (file == "universal-female-young-averagemuscle-averageweight.target.gz") young = weight;
  }
  EXPECT_NEAR(child, 0.5 * (0.5 - 0.3) / (0.5 - 0.1875), 1e-12);
  EXPECT_NEAR(young, 0.5 * (0.3 - 0.1875) / (0.5 - 0.1875), 1e-12);
  m.age = 1.5;
  EXPECT_THROW(makehuman_target_weights(m), InvalidInput);
}

TEST(MakeHumanBody, TopologySkeletonAndWeights) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody& b = body(data);
  EXPECT_EQ(b.num_vertices(), 13380);
  EXPECT_EQ(b.faces().rows(), 26756);
  EXPECT_TRUE(topology_report(b.faces(), b.num_vertices()).is_watertight());
  EXPECT_EQ(b.skeleton().size(), 31);
  EXPECT_EQ(b.skeleton().names[0], "Hips");
  for (const char* n : {"LeftUpLeg", "LeftLeg", "LeftFoot", "Spine1", "Neck1", "Head", "RightForeArm"}) {
    EXPECT_GE(b.skeleton().find(n), 0) << n;
  }
  const SkinWeights& W = b.skin_weights();
  for (Eigen::Index v = 0; v < W.rows(); v += 97) EXPECT_NEAR(W.row(v).sum(), 1.0, 1e-12);
  EXPECT_EQ(b.part_labels().size(), 13380u);
}

TEST(MakeHumanBody, NeutralMeshIsBasePlusTheNeutralTargets) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody& b = body(data);
  const Mesh base = read_mesh(data / "makehuman" / "base.obj");
  Vertices expected = base.V;  // decimetres
  for (const auto& [file, weight] : makehuman_target_weights({})) {
    for (const auto& [i, d] : read_target(data / "makehuman" / "targets" / "macrodetails" / file)) {
      expected.row(i) += weight * d;
    }
  }
  expected *= 0.1;  // metres
  const Vertices got = b.rest_vertices(Eigen::VectorXd());
  ASSERT_EQ(got.rows(), 13380);
  EXPECT_LT((got - expected.topRows(13380)).cwiseAbs().maxCoeff(), 1e-6);
  // About 1.7 m tall, feet near y = -0.85 as in base.obj (Y up, metres).
  EXPECT_NEAR(got.col(1).maxCoeff() - got.col(1).minCoeff(), 1.67, 0.1);
}

TEST(MakeHumanBody, JointsSitInsideTheShapedBody) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody& b = body(data);
  for (const Eigen::VectorXd& beta : {Eigen::VectorXd(), Eigen::VectorXd((Eigen::VectorXd(5) << 0.5, 0.2, 0.3, -0.3, 0.4).finished())}) {
    const Vertices V = b.rest_vertices(beta);
    const JointPositions P = b.joints(beta);
    const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
    for (Eigen::Index j = 0; j < P.rows(); ++j) {
      EXPECT_TRUE((P.row(j).array() >= lo.array()).all() && (P.row(j).array() <= hi.array()).all())
          << b.skeleton().names[static_cast<std::size_t>(j)];
    }
    const auto& s = b.skeleton();
    EXPECT_GT(P(s.find("Head"), 1), P(s.find("Neck"), 1));
    EXPECT_GT(P(s.find("Neck"), 1), P(s.find("Hips"), 1));
    EXPECT_GT(P(s.find("Hips"), 1), P(s.find("LeftLeg"), 1));
    EXPECT_GT(P(s.find("LeftHand"), 0), P(s.find("RightHand"), 0));  // the body's left is +X
  }
}

// The ranges a fit is judged by (judge_shape) are where the model stops changing: past an end the
// mesh is the end's, just inside it differs.
TEST(MakeHumanBody, ShapeRangesEndWhereTheShapeStopsChanging) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody& b = body(data);
  const auto ranges = b.shape_parameter_ranges();
  ASSERT_EQ(static_cast<int>(ranges.size()), b.num_shape_parameters());
  const auto names = b.shape_parameter_names();
  for (int k = 0; k < b.num_shape_parameters(); ++k) {
    SCOPED_TRACE(names[static_cast<std::size_t>(k)]);
    const bool race = k >= 6;  // a race's weight has a floor at 0 and is renormalised above
    Eigen::VectorXd at = Eigen::VectorXd::Zero(b.num_shape_parameters()), past = at, inside = at;
    const double end = race ? ranges[k].lo : ranges[k].hi, out = race ? -0.2 : 0.2;
    at(k) = end;
    past(k) = end + out;
    inside(k) = end - 0.25 * out;
    const Vertices mesh_at = b.rest_vertices(at);
    EXPECT_LT((b.rest_vertices(past) - mesh_at).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT((b.rest_vertices(inside) - mesh_at).cwiseAbs().maxCoeff(), 1e-4);
    if (race) {
      // Above, a race's share of the sum keeps growing: the range has no upper end.
      EXPECT_TRUE(std::isinf(ranges[k].hi));
      Eigen::VectorXd large = Eigen::VectorXd::Zero(b.num_shape_parameters()), larger = large;
      large(k) = 1.0;
      larger(k) = 3.0;
      EXPECT_GT((b.rest_vertices(larger) - b.rest_vertices(large)).cwiseAbs().maxCoeff(), 1e-4);
    }
  }
}

TEST(MakeHumanBody, IdentityPoseGivesTheRestShapeAndShapesDiffer) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody& b = body(data);
  const Eigen::VectorXd male = (Eigen::VectorXd(1) << 0.5).finished();
  const Vertices rest = b.rest_vertices(male);
  EXPECT_LT((b.posed_vertices(male, Pose::identity(31)) - rest).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((rest - b.rest_vertices(Eigen::VectorXd())).rowwise().norm().maxCoeff(), 0.01);
  const Eigen::VectorXd tall = (Eigen::VectorXd(5) << 0, 0, 0, 0, 0.5).finished();
  const Vertices T = b.rest_vertices(tall);
  EXPECT_GT(T.col(1).maxCoeff() - T.col(1).minCoeff(), rest.col(1).maxCoeff() - rest.col(1).minCoeff());
}

// A copy of the asset folder made of links, with one neutral target damaged.
class DamagedTarget : public ::testing::Test {
 protected:
  void make(const fs::path& data, const std::string& bytes) {
    const fs::path src = data / "makehuman";
    fs::create_directories(dir_ / "mh" / "targets" / "macrodetails");
    fs::create_symlink(src / "base.obj", dir_ / "mh" / "base.obj");
    fs::create_directory_symlink(src / "rigs", dir_ / "mh" / "rigs");
    for (const auto& e : fs::directory_iterator(src / "targets" / "macrodetails")) {
      const fs::path to = dir_ / "mh" / "targets" / "macrodetails" / e.path().filename();
      if (e.path().filename() == kDamaged) {
        test::write_text(to, bytes);
      } else if (e.is_directory()) {
        fs::create_directory_symlink(e.path(), to);
      } else {
        fs::create_symlink(e.path(), to);
      }
    }
  }
  static constexpr const char* kDamaged = "caucasian-male-young.target.gz";
  test::TempDir dir_;
};

TEST_F(DamagedTarget, TruncatedFileNamesFileAndLine) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const std::string whole = test::read_text(data / "makehuman" / "targets" / "macrodetails" / kDamaged);
  make(data, whole.substr(0, whole.size() / 2));
  const MakeHumanBody b(dir_ / "mh");
  test::expect_error<InvalidInput>([&] { b.rest_vertices(Eigen::VectorXd()); },
                                   {kDamaged, "truncated"});
  try {
    b.rest_vertices(Eigen::VectorXd());
  } catch (const InvalidInput& e) {
    EXPECT_GT(e.where().line, 1);
  }
}

TEST_F(DamagedTarget, GarbledLineNamesFileAndLine) {
  TSTN_REQUIRE_SHARED_DATA(data);
  std::string gz;
  {
    const fs::path tmp = dir_ / "g.gz";
    gzFile f = gzopen(tmp.c_str(), "wb");
    const std::string text = "0 0.1 0.2 0.3\n1 0.1 zz 0.3\n";
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    gz = test::read_text(tmp);
  }
  make(data, gz);
  const MakeHumanBody b(dir_ / "mh");
  test::expect_error<InvalidInput>([&] { b.rest_vertices(Eigen::VectorXd()); },
                                   {std::string(kDamaged) + ":2:", "index dx dy dz"});
}

TEST(MakeHumanBody, MissingFolderIsAnIoError) {
  test::TempDir dir;
  test::expect_error<IoError>([&] { MakeHumanBody b(dir / "nope"); }, {"nope", "no such folder"});
  fs::create_directories(dir / "empty");
  test::expect_error<IoError>([&] { MakeHumanBody b(dir / "empty"); }, {"base.obj", "no such file"});
}

}  // namespace
}  // namespace tstn::geometry
