// libFuzzer target: the scenario loader, through the code `edl validate` runs
// (LoadFile, ApplyOverrides, ValidateScenario), then Emit and LoadText of the
// resolved scenario as the orchestrator receives it.
//
// Input: YAML text. A line "#set key.path=value" (a YAML comment) is also
// applied as a --set override. The text is written as s.yaml into a private
// folder holding a copy of scenarios/ (so `!include pathfinder_sequence.yaml`
// and data/*.csv resolve), a sub-folder `folder/` and a FIFO `fifo` (targets
// an include must refuse).
//
// Oracle: a ConfigError is the only acceptable failure (it is all `edl
// validate` catches); any other exception, a crash, a sanitizer report, a
// leak or a slow input (-timeout) is a defect.
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "edl/config.hpp"
#include "scenario_check.hpp"

namespace fs = std::filesystem;

namespace {
fs::path g_dir;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_dir = fs::temp_directory_path() / ("edl-fuzz-scenario-" + std::to_string(::getpid()));
  fs::remove_all(g_dir);
  fs::create_directories(g_dir);
  fs::copy(EDL_FUZZ_SCENARIOS, g_dir, fs::copy_options::recursive);
  fs::create_directories(g_dir / "folder");
  ::mkfifo((g_dir / "fifo").c_str(), 0600);
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
  }
  const fs::path file = g_dir / "s.yaml";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
  }
  try {
    edl::config::Document doc = edl::config::LoadFile(file.string());
    edl::config::ApplyOverrides(doc, overrides);
    edl::orch::ValidateScenario(doc);
    // As `edl run` hands it on: the resolved text, read back by the orchestrator.
    const edl::config::Document again = edl::config::LoadText(edl::config::Emit(doc), "<RunConfig>");
    edl::orch::ParseRunParams(edl::config::RootOf(again));
  } catch (const edl::config::ConfigError&) {
  }
  return 0;
}
