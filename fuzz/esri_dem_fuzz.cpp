// libFuzzer target: the ESRI ASCII DEM reader (terrain.model: dem) and its
// queries. Input: the .asc text. Oracle: std::runtime_error (a malformed
// file, naming file and line) is the only acceptable failure; a grid that
// loads answers every query with a finite height within kMaxDemHeight and a
// finite unit normal, or says it has no answer.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "edl/terrain/esri_ascii_dem.hpp"

namespace fs = std::filesystem;

namespace {
fs::path g_file;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_file = fs::temp_directory_path() / ("edl-fuzz-esri-" + std::to_string(::getpid()) + ".asc");
  std::atexit([] {
    std::error_code ec;
    fs::remove(g_file, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(g_file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const edl::terrain::EsriAsciiDem dem(edl::terrain::EsriAsciiDemConfig{g_file.string(), 3389.5e3});
    const auto& g = dem.grid();
    // Query the corners, the centre and points between the cell centres.
    const double x0 = g.xllcorner + 0.5 * g.cellsize, y0 = g.yllcorner + 0.5 * g.cellsize;
    const double w = static_cast<double>(g.ncols - 1) * g.cellsize, h = static_cast<double>(g.nrows - 1) * g.cellsize;
    for (const double fx : {0.0, 0.25, 0.5, 1.0}) {
      for (const double fy : {0.0, 0.3, 0.5, 1.0}) {
        const edl::terrain::TerrainQuery q{(y0 + fy * h) * edl::kDegToRad, (x0 + fx * w) * edl::kDegToRad};
        const edl::terrain::TerrainAnswer a = dem.Query(q);
        if (!a.valid) continue;
        if (!std::isfinite(a.height) || std::abs(a.height) > edl::terrain::kMaxDemHeight ||
            !std::isfinite(a.normal_P.norm()) || std::abs(a.normal_P.norm() - 1.0) > 1e-9) {
          std::abort();
        }
      }
    }
    (void)dem.Describe();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
