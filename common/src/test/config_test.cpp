#include "edl/config.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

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

// --- Hostile scenario files (issue 19, part 5): each is one clear error
// naming file and line, in bounded time.

TEST(ConfigOffNominal, IncludeOfNonRegularFileIsAnError) {
  const fs::path d = TempDir() / "nonregular";
  fs::create_directories(d / "folder");
  const fs::path fifo = d / "fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const char* target : {"folder", "/dev/zero", "fifo"}) {
    Write(d / "main.yaml", std::string("name: x\nvehicle: !include ") + target + "\n");
    const std::string err = ErrorOf([&] { edl::config::LoadFile((d / "main.yaml").string()); });
    EXPECT_NE(err.find(std::string("main.yaml:2:10: vehicle: included file '") + target + "': not a regular file"),
              std::string::npos)
        << target << ": " << err;
  }
  EXPECT_NE(ErrorOf([&] { edl::config::LoadFile("/dev/zero"); }).find("/dev/zero: not a regular file"),
            std::string::npos);
  fs::remove(fifo);
}

TEST(ConfigOffNominal, ComplexKeyIsAnError) {
  const std::string err = ErrorOf([] { edl::config::LoadText("name: x\nv:\n  ? [a, b]\n  : 1\n", "s.yaml"); });
  EXPECT_NE(err.find("s.yaml:3:5: v: a key must be plain text, got a list"), std::string::npos) << err;
}

TEST(ConfigOffNominal, AliasIntoItselfIsAnError) {
  const std::string err = ErrorOf([] { edl::config::LoadText("name: x\nl: &a [1, *a]\n", "s.yaml"); });
  EXPECT_NE(err.find("s.yaml:2:4: l[1]: an alias refers to a map or list that contains it"), std::string::npos)
      << err;
  const std::string err_map = ErrorOf([] { edl::config::LoadText("m: &m {a: {b: *m}}\n", "s.yaml"); });
  EXPECT_NE(err_map.find("m.a.b: an alias refers to a map or list that contains it"), std::string::npos)
      << err_map;
}

TEST(ConfigOffNominal, AliasBombStopsAtTheNodeLimit) {
  // Billion laughs: 9 levels of 10 aliases each expand to 10^9 values.
  std::string text = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string n = std::to_string(i), p = std::string("*a").append(std::to_string(i - 1));
    text.append("a").append(n).append(": &a").append(n).append(" [").append(p);
    for (int j = 1; j < 10; ++j) text.append(", ").append(p);
    text.append("]\n");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string err = ErrorOf([&] { edl::config::LoadText(text, "bomb.yaml"); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(err.find("bomb.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("more than 200000 values with every alias expanded"), std::string::npos) << err;
  EXPECT_LT(seconds, 5.0);
}

TEST(ConfigOffNominal, DeepNestingIsAnError) {
  const std::string text = "a: " + std::string(100, '[') + std::string(100, ']') + "\n";
  const std::string err = ErrorOf([&] { edl::config::LoadText(text, "s.yaml"); });
  EXPECT_NE(err.find("nested more than 64 deep"), std::string::npos) << err;
}

TEST(ConfigOffNominal, DuplicateKeyIsAnError) {
  const std::string err = ErrorOf([] { edl::config::LoadText("a: 1\nb:\n  c: 2\n  c: 3\n", "s.yaml"); });
  EXPECT_NE(err.find("s.yaml:4:3: b.c: duplicate key (first at 3:3)"), std::string::npos) << err;
  const fs::path d = TempDir();
  Write(d / "dup.yaml", "name: x\nname: y\n");
  const std::string err_file = ErrorOf([&] { edl::config::LoadFile((d / "dup.yaml").string()); });
  EXPECT_NE(err_file.find("dup.yaml:2:1: name: duplicate key (first at 1:1)"), std::string::npos) << err_file;
}

TEST(ConfigOffNominal, SecondDocumentIsAnError) {
  const std::string err = ErrorOf([] { edl::config::LoadText("a: 1\n---\nb: 2\n", "s.yaml"); });
  EXPECT_NE(err.find("s.yaml:2:1: a second YAML document"), std::string::npos) << err;
}

TEST(ConfigOffNominal, NonFiniteNumbersAreErrors) {
  for (const char* v : {"1e309", "-1e309", "inf", "-Infinity", "nan", "0x1p2000"}) {
    auto doc = edl::config::LoadText(std::string("gm: ") + v + "\n", "s.yaml");
    const auto root = edl::config::RootOf(doc);
    const std::string err = ErrorOf([&] { root.Number("gm", edl::config::kPositive); });
    EXPECT_NE(err.find(std::string("s.yaml:1:5: gm: expected a finite number, got '") + v + "'"), std::string::npos)
        << v << ": " << err;
  }
}

TEST(ConfigOffNominal, IncludeDepthAndCountAreLimited) {
  const fs::path d = TempDir() / "deep";
  fs::create_directories(d);
  const auto name = [](char c, int i) { return std::string(1, c).append(std::to_string(i)).append(".yaml"); };
  for (int i = 0; i < 20; ++i) Write(d / name('f', i), std::string("x: !include ").append(name('f', i + 1)).append("\n"));
  Write(d / "f20.yaml", "x: 1\n");
  const std::string err = ErrorOf([&] { edl::config::LoadFile((d / "f0.yaml").string()); });
  EXPECT_NE(err.find("f16.yaml:1:4: x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x: includes nested more than 16 deep"),
            std::string::npos)
      << err;
  // 4 levels of 8 includes each: 4096 files read, past the total of 256.
  for (int i = 0; i < 4; ++i) {
    std::string text;
    for (int j = 0; j < 8; ++j) text.append(name('k', j)).append(": !include ").append(name('g', i + 1)).append("\n");
    Write(d / name('g', i), text);
  }
  Write(d / "g4.yaml", "x: 1\n");
  const std::string err_count = ErrorOf([&] { edl::config::LoadFile((d / "g0.yaml").string()); });
  EXPECT_NE(err_count.find("more than 256 includes in all"), std::string::npos) << err_count;
}

TEST(ConfigOffNominal, OversizedFileIsAnError) {
  const fs::path d = TempDir();
  Write(d / "big.yaml", "a: \"" + std::string(5u << 20, 'x') + "\"\n");
  Write(d / "inc.yaml", "name: x\nbig: !include big.yaml\n");
  const std::string err = ErrorOf([&] { edl::config::LoadFile((d / "inc.yaml").string()); });
  EXPECT_NE(err.find("inc.yaml:2:6: big: included file 'big.yaml': 5242886 bytes, more than the limit of 4194304"),
            std::string::npos)
      << err;
  EXPECT_NE(ErrorOf([&] { edl::config::LoadText(std::string(5u << 20, ' '), "<text>"); })
                .find("<text>: 5242880 bytes, more than the limit"),
            std::string::npos);
}

TEST(ConfigOffNominal, IncludeInTextIsAnError) {
  const std::string err = ErrorOf([] { edl::config::LoadText("a: !include b.yaml\n", "<received>"); });
  EXPECT_NE(err.find("<received>:1:4: a: !include is not available here"), std::string::npos) << err;
}

// --- --set (issue 19, part 6).

TEST(ConfigNominal, OverrideOfAnIndexedElementAssigns) {
  auto doc = edl::config::LoadText("l: [{x: 1}, {x: 2}, {x: 3}]\n", "s.yaml");
  edl::config::ApplyOverrides(doc, {"l[2]={x: 7}", "l[0]=garbage"});
  const auto root = edl::config::RootOf(doc);
  const auto l = root.Sequence("l");
  EXPECT_DOUBLE_EQ(l[1].Number("x"), 2.0);
  EXPECT_DOUBLE_EQ(l[2].Number("x"), 7.0);
  const std::string err = ErrorOf([&] { l[0].Number("x"); });
  EXPECT_NE(err.find("--set l[0]=garbage: l[0]: expected a map of keys, got 'garbage'"), std::string::npos) << err;
}

TEST(ConfigOffNominal, OverrideOfAMissingElementIsAnError) {
  auto doc = edl::config::LoadText("l: [1, 2]\nm: {a: 1}\n", "s.yaml");
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"l[2]=garbage"}); })
                .find("--set l[2]=garbage: l has no element [2] (it has 2)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"m[0]=1"}); }).find("m has no element [0] (not a list)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"l[99999999999999999999]=1"}); }).find("bad index"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"m.=1"}); }).find("empty key in path"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"m.a={b: 1, b: 2}"}); })
                .find("--set m.a={b: 1, b: 2}: value is not valid YAML: b: duplicate key"),
            std::string::npos);
}

TEST(ConfigNominal, OverridesKeepRelativeFilesResolvingAgainstTheirFile) {
  const fs::path d = TempDir() / "rel";
  fs::create_directories(d);
  Write(d / "data.csv", "1\n");
  Write(d / "m.yaml", "l:\n  - {t: data.csv, x: 1}\n  - {t: data.csv, x: 2}\n");
  auto doc = edl::config::LoadFile((d / "m.yaml").string());
  // Overrides of an element's key, of another element and a rejected one move nothing.
  edl::config::ApplyOverrides(doc, {"l[0].x=5", "l[1]={t: data.csv, x: 3}"});
  EXPECT_NE(ErrorOf([&] { edl::config::ApplyOverrides(doc, {"l[0]"}); }).find("expected key.path=value"),
            std::string::npos);
  const auto root = edl::config::RootOf(doc);
  const auto l = root.Sequence("l");
  EXPECT_EQ(l[0].File("t"), (d / "data.csv").string());
  EXPECT_DOUBLE_EQ(l[0].Number("x"), 5.0);
  // The replaced element was written on the command line: relative to the working directory.
  const std::string err = ErrorOf([&] { l[1].File("t"); });
  EXPECT_NE(err.find("--set l[1]={t: data.csv, x: 3}: l[1].t: file 'data.csv' not found (looked for " +
                     (fs::current_path() / "data.csv").string()),
            std::string::npos)
      << err;
}

TEST(ConfigOffNominal, FileValueThatIsADeviceIsAnError) {
  // A data table named as /dev/zero was read for ever by the table's reader.
  auto doc = edl::config::LoadText("table: /dev/zero\n", "s.yaml");
  const auto root = edl::config::RootOf(doc);
  const std::string err = ErrorOf([&] { root.File("table"); });
  EXPECT_NE(err.find("s.yaml:1:8: table: '/dev/zero' is not a regular file"), std::string::npos) << err;
}
