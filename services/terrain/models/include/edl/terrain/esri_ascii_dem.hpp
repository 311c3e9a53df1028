// Digital elevation model from an ESRI ASCII Grid (.asc) file.
//
// File: x is east longitude [deg], y is latitude [deg]. Header lines
// "key value" (keys case-insensitive): ncols, nrows, xllcorner|xllcenter,
// yllcorner|yllcenter, cellsize (all required), NODATA_value (optional).
// Then nrows lines of exactly ncols heights [m], first line = northernmost
// row. Blank lines are ignored; CRLF line ends are accepted.
//
// Query: bilinear interpolation between cell centres. The answer is invalid
// outside the rectangle spanned by the outermost cell centres (no
// extrapolation) or when any of the 4 corners of the containing cell is
// NODATA. A query longitude is also tried shifted by +-360 deg, so grids in
// [0, 360) work with queries in [-180, 180]. The normal comes from the
// gradient of the bilinear surface, with north/east distances on the sphere
// of radius reference_radius (dN = R dlat, dE = R cos(lat) dlon).
//
// Any malformed input throws std::runtime_error "<path>:<line>: <what>"
// (missing file: "<path>: cannot open file"). The grid is capped at
// kMaxCells values and at least 2 x 2.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "edl/terrain/terrain_source.hpp"

namespace edl::terrain {

// A grid as written in a file, corner-registered.
struct EsriGrid {
  std::size_t ncols{0};
  std::size_t nrows{0};
  double xllcorner{0.0};  // [deg] west edge of the west column
  double yllcorner{0.0};  // [deg] south edge of the south row
  double cellsize{0.0};   // [deg]
  std::optional<double> nodata_value;
  std::vector<double> values;  // [m] row-major, row 0 = northernmost
};

struct EsriAsciiDemConfig {
  std::string path;              // .asc file
  double reference_radius{0.0};  // [m] > 0, converts degrees to metres
};

class EsriAsciiDem final : public TerrainSource {
 public:
  static constexpr double kMaxCells = 2e8;

  // Loads and validates the file. Throws std::invalid_argument for a bad
  // reference_radius, std::runtime_error for a bad file.
  explicit EsriAsciiDem(EsriAsciiDemConfig config);

  TerrainAnswer Query(const TerrainQuery& q) const override;
  std::string Describe() const override;

  const EsriGrid& grid() const { return grid_; }
  const EsriAsciiDemConfig& config() const { return config_; }

  // Writes grid as an .asc file (xllcorner/yllcorner, 17 significant digits).
  // Throws std::invalid_argument if values.size() != ncols * nrows,
  // std::runtime_error if the file cannot be written.
  static void WriteEsriAsciiDem(const std::string& path, const EsriGrid& grid);

 private:
  double At(std::size_t col, std::size_t row_from_south) const;

  EsriAsciiDemConfig config_;
  EsriGrid grid_;
  double x0_deg_{0.0};  // centre longitude of the west column
  double y0_deg_{0.0};  // centre latitude of the south row
};

}  // namespace edl::terrain
