// libFuzzer target: the ESRI ASCII DEM reader (terrain.model: dem) and its
// queries. Input: the .asc text. Oracle: std::runtime_error (a malformed
// file, naming file and line) is the only acceptable failure; a grid that
// loads answers every query with a finite height within kMaxDemHeight and a
// finite unit normal, or says it has no answer.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "edl/terrain/esri_ascii_dem.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  edl::fuzz::MakeInputFile("esri", ".asc");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = edl::fuzz::WriteInput(data, size);
  try {
    const edl::terrain::EsriAsciiDem dem(edl::terrain::EsriAsciiDemConfig{file, 3389.5e3});
    const auto& g = dem.grid();
    // Query the corners, the centre and points between the cell centres.
    const double x0 = g.xllcorner + 0.5 * g.cellsize, y0 = g.yllcorner + 0.5 * g.cellsize;
    const double w = static_cast<double>(g.ncols - 1) * g.cellsize, h = static_cast<double>(g.nrows - 1) * g.cellsize;
    for (const double fx : {0.0, 0.25, 0.5, 1.0}) {
      for (const double fy : {0.0, 0.3, 0.5, 1.0}) {
        const edl::terrain::TerrainQuery q{(y0 + fy * h) * edl::kDegToRad, (x0 + fx * w) * edl::kDegToRad};
        edl::fuzz::CheckAnswer(dem.Query(q));
      }
    }
    (void)dem.Describe();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
