// libFuzzer target: the GDAL DEM reader (GdalDem: georeferencing, SRS,
// band read, nodata, scale/offset, the height bound) and its queries and
// patches. Input: the bytes of a raster file (GeoTIFF, ESRI ASCII, ...),
// written to a private temporary file (GdalDem takes a path and wants a
// regular file; GDAL's drivers pick the format from the content).
// max_cells is 2^20 here, not the production 4e8, so a header that claims
// a huge raster is not an out-of-memory report of the fuzzer.
// Oracle: std::runtime_error is the only acceptable failure; a DEM that
// loads answers with finite heights within kMaxDemHeight and unit normals.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "edl/terrain/gdal_dem.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  edl::fuzz::MakeInputFile("gdal", ".dem");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = edl::fuzz::WriteInput(data, size);
  try {
    edl::terrain::GdalDemConfig cfg;
    cfg.path = file;
    cfg.max_cells = static_cast<double>(1 << 20);
    const edl::terrain::GdalDem dem(cfg);
    const double rmax = static_cast<double>(dem.rows() - 1), cmax = static_cast<double>(dem.cols() - 1);
    for (const double fr : {0.0, 0.4, 1.0}) {
      for (const double fc : {0.0, 0.6, 1.0}) {
        const edl::terrain::TerrainQuery q{dem.RowLat(fr * rmax), dem.ColLon(fc * cmax)};
        edl::fuzz::CheckAnswer(dem.Query(q));
      }
    }
    (void)dem.Describe();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
