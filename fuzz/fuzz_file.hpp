// For the libFuzzer targets whose reader takes a path (the DEM readers): each
// input is written to one private temporary file, removed at exit, and a
// loaded terrain's answers are checked the same way.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "edl/terrain/terrain_source.hpp"

namespace edl::fuzz {

// The file of this process: <tmp>/edl-fuzz-<tag>-<pid><suffix>.
inline std::filesystem::path& InputFile() {
  static std::filesystem::path f;
  return f;
}

// From LLVMFuzzerInitialize.
inline void MakeInputFile(const std::string& tag, const std::string& suffix) {
  InputFile() = std::filesystem::temp_directory_path() / ("edl-fuzz-" + tag + "-" + std::to_string(::getpid()) + suffix);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove(InputFile(), ec);
  });
}

// Replaces the file's content with the input; returns its path.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(InputFile(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  return InputFile().string();
}

// The oracle for a terrain answer: invalid, or a finite height within
// kMaxDemHeight and a finite unit normal; anything else aborts (a finding).
inline void CheckAnswer(const terrain::TerrainAnswer& a) {
  if (!a.valid) return;
  if (!std::isfinite(a.height) || std::abs(a.height) > terrain::kMaxDemHeight || !std::isfinite(a.normal_P.norm()) ||
      std::abs(a.normal_P.norm() - 1.0) > 1e-9) {
    std::abort();
  }
}

}  // namespace edl::fuzz
