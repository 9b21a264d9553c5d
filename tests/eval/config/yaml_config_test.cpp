#include "eval/config/yaml_config.hpp"

#include <gtest/gtest.h>

namespace sylva::eval {
namespace {

struct Toy {
  double speed = 1.5;
  int count = 2;
  bool on = false;
  std::string name = "a";
  std::vector<Eigen::Vector3d> points;
};

template <class V>
void VisitToy(V& v, Toy& t) {
  v("speed", t.speed);
  v("count", t.count);
  v("on", t.on);
  v("name", t.name);
  v("points", t.points);
}

Toy Read(const std::string& text, ConfigSource* src) {
  Toy t;
  YamlIn in(YAML::Load(text), "", src);
  VisitToy(in, t);
  in.Finish();
  return t;
}

TEST(YamlConfig, ReadsValuesAndKeepsDefaultsForAbsentKeys) {
  ConfigSource src("toy.yaml");
  const Toy t = Read("speed: 3.25\non: true\npoints: [[1, 2, 3]]\n", &src);
  EXPECT_EQ(t.speed, 3.25);
  EXPECT_EQ(t.count, 2);
  EXPECT_TRUE(t.on);
  ASSERT_EQ(t.points.size(), 1u);
  EXPECT_EQ(t.points[0].y(), 2);
}

TEST(YamlConfig, LocatesKeysByLineAndOverrides) {
  ConfigSource src("toy.yaml");
  YAML::Node root = YAML::Load("a: 1\nb:\n  c: 2\n");
  ApplyOverride("b.d=5", &root, &src);
  YamlIn in(root, "", &src);
  EXPECT_EQ(src.Locate("b"), "toy.yaml:2");  // keys get their lines when their map is read
  EXPECT_EQ(src.Locate("b.d"), "--set b.d=5");
  EXPECT_EQ(src.Locate("b.c.deeper"), "toy.yaml:2");  // nearest located parent
  YamlIn sub(root["b"], "b", &src);
  EXPECT_EQ(src.Locate("b.c"), "toy.yaml:3");
  EXPECT_EQ(root["b"]["d"].as<int>(), 5);
}

TEST(YamlConfig, OverridesReachListItemsByTypeOrIndex) {
  ConfigSource src("t.yaml");
  YAML::Node root =
      YAML::Load("perturb:\n  - {type: noise, scale: 2}\n  - {type: outliers, ratio: 0.1}\n");
  ApplyOverride("perturb.outliers.ratio=0.3", &root, &src, {"perturb"});
  EXPECT_DOUBLE_EQ(root["perturb"][1]["ratio"].as<double>(), 0.3);
  ApplyOverride("perturb.0.scale=4", &root, &src, {"perturb"});
  EXPECT_DOUBLE_EQ(root["perturb"][0]["scale"].as<double>(), 4);
  ApplyOverride("perturb.dropout.start_s=5", &root, &src, {"perturb"});  // no such item: appended
  ASSERT_EQ(root["perturb"].size(), 3u);
  EXPECT_EQ(root["perturb"][2]["type"].Scalar(), "dropout");
  EXPECT_THROW(ApplyOverride("perturb.7.scale=1", &root, &src, {"perturb"}), ConfigError);
  // A typed list not there yet is started as a list.
  YAML::Node empty(YAML::NodeType::Map);
  ApplyOverride("perturb.noise.scale=3", &empty, &src, {"perturb"});
  ASSERT_TRUE(empty["perturb"].IsSequence());
  EXPECT_EQ(empty["perturb"][0]["type"].Scalar(), "noise");
  EXPECT_DOUBLE_EQ(empty["perturb"][0]["scale"].as<double>(), 3);
}

TEST(YamlConfig, WrongTypesAndUnknownKeysAreErrors) {
  ConfigSource src("toy.yaml");
  EXPECT_THROW(Read("count: 2.5\n", &src), ConfigError);
  EXPECT_THROW(Read("speed: .nan\n", &src), ConfigError);
  EXPECT_THROW(Read("on: maybe\n", &src), ConfigError);
  try {
    Read("speed: 1\nsped: 2\n", &src);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "toy.yaml:2: sped: unknown key (known here: count, name, on, points, speed)"),
              std::string::npos)
        << e.what();
  }
}

TEST(YamlConfig, WritesWhatItReads) {
  Toy t;
  t.speed = 0.1;  // not exactly representable: must still round-trip
  t.points = {{1, 2, 3}};
  YAML::Emitter e;
  e << YAML::BeginMap;
  YamlOut out(&e);
  VisitToy(out, t);
  e << YAML::EndMap;
  ConfigSource src("x");
  const Toy back = Read(e.c_str(), &src);
  EXPECT_EQ(back.speed, 0.1);
  EXPECT_EQ(back.name, "a");
  EXPECT_EQ(back.points[0].z(), 3);
}

}  // namespace
}  // namespace sylva::eval
