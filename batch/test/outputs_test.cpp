// Outputs taken from a run folder written here in the orchestrator's
// formats (orchestrator/README.md, "Outputs"), against the values put in.
#include "edl/batch/outputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace edl::batch {
namespace {

class RunFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("edl_outputs_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "telemetry");
    std::ofstream(dir_ / "summary.json") << R"({"status": "ok", "steps": 4, "peak_deceleration_g": 17.5,
      "lateness_s": null, "slowest_step": {"step": 2, "wall_s": 0.001}, "scenario": "x"})";
    std::ofstream(dir_ / "events.csv") << "step,t_s,source,name,detail\n"
                                          "0,0,orchestrator,run_start,\"domain 1\"\n"
                                          "2,0.02,statemachine,flight_train:parachute,\"mach 1.6, q 500\"\n"
                                          "3,0.03,statemachine,flight_train:parachute,\"again\"\n";
    std::ofstream(dir_ / "telemetry" / "lander.csv") << "t_s,alt_m,mach\n0,100,nan\n0.01,90,2.0\n0.02,80,1.6\n0.03,75,1.2\n0.04,7";
  }
  void TearDown() override { fs::remove_all(dir_); }
  OutputSpec Spec(OutputSpec::Kind k, std::string name) {
    OutputSpec o;
    o.kind = k;
    o.name = std::move(name);
    o.where = "c.yaml:1:1";
    return o;
  }
  fs::path dir_;
};

TEST_F(RunFolder, EveryKindOfOutput) {
  std::vector<OutputSpec> s;
  s.push_back(Spec(OutputSpec::Kind::kSummary, "g"));
  s.back().field = "peak_deceleration_g";
  s.push_back(Spec(OutputSpec::Kind::kSummary, "slow"));
  s.back().field = "slowest_step.step";
  s.push_back(Spec(OutputSpec::Kind::kEventTime, "t_chute"));
  s.back().event = "flight_train:parachute";
  s.push_back(Spec(OutputSpec::Kind::kColumn, "mach_chute"));
  s.back().field = "lander.mach";
  s.back().at = OutputSpec::At::kEvent;
  s.back().event = "flight_train:parachute";
  s.push_back(Spec(OutputSpec::Kind::kColumn, "alt_end"));
  s.back().field = "lander.alt_m";  // the cut last row is not a step
  s.push_back(Spec(OutputSpec::Kind::kColumn, "alt_start"));
  s.back().field = "lander.alt_m";
  s.back().at = OutputSpec::At::kStart;
  s.push_back(Spec(OutputSpec::Kind::kColumn, "mach_max"));
  s.back().field = "lander.mach";
  s.back().at = OutputSpec::At::kMax;
  s.push_back(Spec(OutputSpec::Kind::kColumn, "mach_min"));
  s.back().field = "lander.mach";
  s.back().at = OutputSpec::At::kMin;
  s.push_back(Spec(OutputSpec::Kind::kExpr, "ratio"));
  s.back().expr = "g / max(mach_chute, 1) + sqrt(alt_start)";
  s.push_back(Spec(OutputSpec::Kind::kEventTime, "never"));
  s.back().event = "bridle_cut";
  s.push_back(Spec(OutputSpec::Kind::kExpr, "uses_missing"));
  s.back().expr = "never + 1";
  s.push_back(Spec(OutputSpec::Kind::kSummary, "null_field"));
  s.back().field = "lateness_s";
  const Extracted x = ExtractOutputs(dir_.string(), s);
  ASSERT_EQ(x.values.size(), s.size());
  EXPECT_EQ(x.values[0], 17.5);
  EXPECT_EQ(x.values[1], 2.0);
  EXPECT_EQ(x.values[2], 0.02);
  EXPECT_EQ(x.values[3], 1.6);
  EXPECT_EQ(x.values[4], 75.0);
  EXPECT_EQ(x.values[5], 100.0);
  EXPECT_EQ(x.values[6], 2.0);
  EXPECT_EQ(x.values[7], 1.2);
  EXPECT_DOUBLE_EQ(*x.values[8], 17.5 / 1.6 + 10.0);
  EXPECT_FALSE(x.values[9]);
  EXPECT_FALSE(x.values[10]);
  EXPECT_FALSE(x.values[11]);
}

TEST_F(RunFolder, MissingThingsAreErrorsThatSayWhatIsThere) {
  auto error_of = [&](OutputSpec o) {
    try {
      ExtractOutputs(dir_.string(), {o});
    } catch (const OutputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  OutputSpec a = Spec(OutputSpec::Kind::kSummary, "a");
  a.field = "peak_g";
  EXPECT_NE(error_of(a).find("no field 'peak_g' (numeric fields: "), std::string::npos) << error_of(a);
  EXPECT_NE(error_of(a).find("peak_deceleration_g"), std::string::npos);
  OutputSpec b = Spec(OutputSpec::Kind::kColumn, "b");
  b.field = "lander.speed";
  EXPECT_NE(error_of(b).find("has no column 'speed' (columns: t_s, alt_m, mach)"), std::string::npos) << error_of(b);
  OutputSpec c = Spec(OutputSpec::Kind::kColumn, "c");
  c.field = "rover.alt_m";
  EXPECT_NE(error_of(c).find("no telemetry/rover.csv (bodies and instruments: lander)"), std::string::npos) << error_of(c);
  OutputSpec d = Spec(OutputSpec::Kind::kSummary, "d");
  d.field = "scenario";
  EXPECT_NE(error_of(d).find("is not a number"), std::string::npos);
  fs::remove(dir_ / "summary.json");
  EXPECT_NE(error_of(a).find("cannot read"), std::string::npos);
}

}  // namespace
}  // namespace edl::batch
