#include "edl/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using edl::config::ConfigError;

namespace {

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() / ("edl_config_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

fs::path Write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigNominal, ReadsTypedValues) {
  auto doc = edl::config::LoadText("a: 1.5\nb: {c: true, d: text}\nn: [1, 2, 3]\n", "t.yaml");
  auto root = edl::config::RootOf(doc);
  EXPECT_DOUBLE_EQ(root.Number("a"), 1.5);
  auto b = root.Child("b");
  EXPECT_TRUE(b.Bool("c"));
  EXPECT_EQ(b.String("d"), "text");
  EXPECT_EQ(root.Numbers("n").size(), 3u);
  EXPECT_DOUBLE_EQ(root.Number("missing", 7.0), 7.0);
  b.Finish();
  root.Finish();
}

TEST(ConfigOffNominal, UnknownKeyNamesFileLineAndKey) {
  auto doc = edl::config::LoadText("vehicle:\n  mass_kg: 5\n  masss_kg: 6\n", "s.yaml");
  auto root = edl::config::RootOf(doc);
  auto v = root.Child("vehicle");
  v.Number("mass_kg");
  const std::string err = ErrorOf([&] { v.Finish(); });
  EXPECT_NE(err.find("s.yaml:3:3"), std::string::npos) << err;
  EXPECT_NE(err.find("vehicle.masss_kg"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean 'mass_kg'"), std::string::npos) << err;
}

TEST(ConfigOffNominal, WrongTypeNamesLineAndKey) {
  auto doc = edl::config::LoadText("a:\n  b: heavy\n", "s.yaml");
  auto root = edl::config::RootOf(doc);
  const std::string err = ErrorOf([&] { root.Child("a").Number("b"); });
  EXPECT_NE(err.find("s.yaml:2:6: a.b: expected a number, got 'heavy'"), std::string::npos) << err;
}

TEST(ConfigOffNominal, OutOfRangeAndMissing) {
  auto doc = edl::config::LoadText("a: -2\n", "s.yaml");
  auto root = edl::config::RootOf(doc);
  EXPECT_NE(ErrorOf([&] { root.Number("a", edl::config::kPositive); }).find("must be > 0 (got -2)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { root.Number("b"); }).find("b: missing required key"), std::string::npos);
}

TEST(ConfigNominal, IncludesKeepTheirFileInErrors) {
  const fs::path d = TempDir();
  Write(d / "vehicle.yaml", "mass_kg: 10\nbad: 1\n");
  Write(d / "main.yaml", "vehicle: !include vehicle.yaml\n");
  auto doc = edl::config::LoadFile((d / "main.yaml").string());
  auto root = edl::config::RootOf(doc);
  auto v = root.Child("vehicle");
  EXPECT_DOUBLE_EQ(v.Number("mass_kg"), 10.0);
  const std::string err = ErrorOf([&] { v.Finish(); });
  EXPECT_NE(err.find("vehicle.yaml:2:1: vehicle.bad: unknown key"), std::string::npos) << err;
}

TEST(ConfigOffNominal, MissingFileNamesKey) {
  const fs::path d = TempDir();
  Write(d / "m.yaml", "table: nothere.csv\n");
  auto doc = edl::config::LoadFile((d / "m.yaml").string());
  auto root = edl::config::RootOf(doc);
  const std::string err = ErrorOf([&] { root.File("table"); });
  EXPECT_NE(err.find("m.yaml:1:8: table: file 'nothere.csv' not found"), std::string::npos) << err;
}

TEST(ConfigOffNominal, SyntaxErrorNamesLine) {
  const fs::path d = TempDir();
  Write(d / "bad.yaml", "a: 1\nb: [1, 2\n");
  const std::string err = ErrorOf([&] { edl::config::LoadFile((d / "bad.yaml").string()); });
  EXPECT_NE(err.find("bad.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("YAML syntax error"), std::string::npos) << err;
}

TEST(ConfigNominal, OverridesApplyAndAreNamedInErrors) {
  auto doc = edl::config::LoadText("a: {b: 1}\nl: [{x: 1}, {x: 2}]\n", "s.yaml");
  edl::config::ApplyOverrides(doc, {"a.b=2.5", "l[1].x=9", "new.key=abc"});
  auto root = edl::config::RootOf(doc);
  EXPECT_DOUBLE_EQ(root.Child("a").Number("b"), 2.5);
  EXPECT_DOUBLE_EQ(root.Sequence("l")[1].Number("x"), 9.0);
  const std::string err = ErrorOf([&] { root.Child("new").Number("key"); });
  EXPECT_NE(err.find("--set new.key=abc"), std::string::npos) << err;
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"l[5].x=1"}); }).find("no element [5]"),
            std::string::npos);
}

TEST(ConfigNominal, EmitRoundTrips) {
  auto doc = edl::config::LoadText("a: 0.1\nb: [1, 2]\n", "s.yaml");
  auto again = edl::config::LoadText(edl::config::Emit(doc), "<emitted>");
  auto root = edl::config::RootOf(again);
  EXPECT_EQ(root.Number("a"), 0.1);
  EXPECT_EQ(root.Numbers("b")[1], 2.0);
}
