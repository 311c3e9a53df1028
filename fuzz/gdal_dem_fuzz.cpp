// libFuzzer target: the GDAL DEM reader (GdalDem: georeferencing, SRS,
// band read, nodata, scale/offset, the height bound) and its queries and
// patches. Input: the bytes of a raster file (GeoTIFF, ESRI ASCII, ...),
// written to a private temporary file (GdalDem takes a path and wants a
// regular file; GDAL's drivers pick the format from the content).
// max_cells is 2^20 here, not the production 4e8, so a header that claims
// a huge raster is not an out-of-memory report of the fuzzer.
// Oracle: std::runtime_error is the only acceptable failure; a DEM that
// loads answers with finite heights within kMaxDemHeight and unit normals.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "edl/terrain/gdal_dem.hpp"

namespace fs = std::filesystem;

namespace {
fs::path g_file;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_file = fs::temp_directory_path() / ("edl-fuzz-gdal-" + std::to_string(::getpid()) + ".dem");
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
    edl::terrain::GdalDemConfig cfg;
    cfg.path = g_file.string();
    cfg.max_cells = static_cast<double>(1 << 20);
    const edl::terrain::GdalDem dem(cfg);
    const double rmax = static_cast<double>(dem.rows() - 1), cmax = static_cast<double>(dem.cols() - 1);
    for (const double fr : {0.0, 0.4, 1.0}) {
      for (const double fc : {0.0, 0.6, 1.0}) {
        const edl::terrain::TerrainQuery q{dem.RowLat(fr * rmax), dem.ColLon(fc * cmax)};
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
