#include "eval/config/yaml_document.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "eval/config/config_error.hpp"

namespace sylva::eval {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlDocument, EveryErrorNamesTheFileTheLineAndTheKey) {
  const YamlDocument doc =
      YamlDocument::Parse("a: 1\nb: [x, y]\nc:\n  d: .inf\n  e: {f: 2}\n", "t.yaml");
  EXPECT_EQ(doc.Text(doc.root()["a"], "a"), "1");
  EXPECT_EQ(ErrorOf([&] { doc.Text(doc.root()["b"], "b"); }),
            "t.yaml:2: b: expected a single value (number, true/false or text)");
  EXPECT_EQ(doc.TextList(doc.root()["b"], "b"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(ErrorOf([&] { doc.TextList(doc.root()["a"], "a"); }),
            "t.yaml:1: a: expected a non-empty list of values");
  EXPECT_EQ(doc.Number(doc.root()["a"], "a"), 1.0);
  EXPECT_EQ(ErrorOf([&] { doc.Number(doc.root()["c"]["d"], "c.d"); }),
            "t.yaml:4: c.d: expected a finite number");
  EXPECT_EQ(ErrorOf([&] { doc.Number(doc.root()["b"][0], "b[0]"); }),
            "t.yaml:2: b[0]: expected a number");
  EXPECT_EQ(ErrorOf([&] { doc.CheckKeys(doc.root()["c"], "c", {"d"}); }),
            "t.yaml:5: c.e: unknown key (known here: d)");
  EXPECT_EQ(ErrorOf([&] { doc.CheckKeys(doc.root(), "", {"a", "b", "c"}); }), "no error");
}

TEST(YamlDocument, FindsRepeatedKeysAtAnyDepth) {
  const YamlDocument doc =
      YamlDocument::Parse("a:\n  - {x: 1}\n  - x: 1\n    y: 2\n    x: 3\n", "d.yaml");
  EXPECT_EQ(ErrorOf([&] { doc.CheckDuplicateKeys(doc.root(), ""); }),
            "d.yaml:5: a[1].x: duplicate key");
}

TEST(YamlDocument, BadTextMissingFilesAndNonMapsAreErrors) {
  EXPECT_EQ(
      ErrorOf([] { YamlDocument::Parse("a: [1,\nb: 2\n", "bad.yaml"); }).rfind("bad.yaml:", 0), 0u);
  EXPECT_NE(
      ErrorOf([] { YamlDocument::Parse("a: [1,\nb: 2\n", "bad.yaml"); }).find("not valid YAML"),
      std::string::npos);
  EXPECT_EQ(ErrorOf([] { YamlDocument::Load("/nonexistent/s.yaml", "sweep file"); }),
            "/nonexistent/s.yaml: cannot read the sweep file");
  const YamlDocument list = YamlDocument::Parse("- 1\n- 2\n", "l.yaml");
  EXPECT_EQ(ErrorOf([&] { list.ExpectMap("a gate", "name, sweep, criteria"); }),
            "l.yaml: a gate is a map of keys (name, sweep, criteria)");
  const auto path = std::filesystem::temp_directory_path() / "sylva_yaml_document_test.yaml";
  std::ofstream(path) << "name: x\n";
  EXPECT_EQ(YamlDocument::Load(path.string(), "gate file")
                .Text(YamlDocument::Load(path.string(), "gate file").root()["name"], "name"),
            "x");
  std::filesystem::remove(path);
  EXPECT_EQ(KeyPath("", "a"), "a");
  EXPECT_EQ(KeyPath("axes[0]", "key"), "axes[0].key");
}

}  // namespace
}  // namespace sylva::eval
