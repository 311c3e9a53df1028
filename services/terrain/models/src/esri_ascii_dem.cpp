#include "edl/terrain/esri_ascii_dem.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

namespace edl::terrain {
namespace {

[[noreturn]] void Fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> Tokenize(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const std::size_t start = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// Whole token must be a finite decimal number.
bool ParseDouble(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);  // from_chars rejects '+'
  if (tok.empty()) return false;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || ptr != tok.data() + tok.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool ParseCount(std::string_view tok, long long& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || ptr != tok.data() + tok.size()) return false;
  out = v;
  return true;
}

std::string Lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

struct HeaderValue {
  double value{0.0};
  std::size_t line{0};  // 0 = absent
};

struct Header {
  HeaderValue ncols, nrows, xll, yll, cellsize, nodata;
  bool x_is_center{false};
  bool y_is_center{false};
};

void SetOnce(const std::string& path, std::size_t line, const std::string& key, HeaderValue& hv,
             double v) {
  if (hv.line != 0) {
    Fail(path, line, "header key '" + key + "' repeated (first on line " + std::to_string(hv.line) + ")");
  }
  hv.value = v;
  hv.line = line;
}

void ParseHeaderLine(const std::string& path, std::size_t line, const std::vector<std::string_view>& tok,
                     Header& h) {
  const std::string key = Lower(tok[0]);
  HeaderValue* slot = nullptr;
  bool count = false;
  if (key == "ncols") {
    slot = &h.ncols;
    count = true;
  } else if (key == "nrows") {
    slot = &h.nrows;
    count = true;
  } else if (key == "xllcorner" || key == "xllcenter") {
    slot = &h.xll;
  } else if (key == "yllcorner" || key == "yllcenter") {
    slot = &h.yll;
  } else if (key == "cellsize") {
    slot = &h.cellsize;
  } else if (key == "nodata_value") {
    slot = &h.nodata;
  } else {
    Fail(path, line, "unknown header key '" + std::string(tok[0]) + "'");
  }
  if (tok.size() != 2) {
    Fail(path, line, "header key '" + std::string(tok[0]) + "' needs exactly one value, got " +
                         std::to_string(tok.size() - 1));
  }
  double v = 0.0;
  if (count) {
    long long n = 0;
    if (!ParseCount(tok[1], n) || n <= 0) {
      Fail(path, line, "'" + std::string(tok[0]) + "' must be a positive integer, got '" +
                           std::string(tok[1]) + "'");
    }
    if (static_cast<double>(n) > EsriAsciiDem::kMaxCells) {
      Fail(path, line, "'" + std::string(tok[0]) + "' = " + std::string(tok[1]) + " is absurdly large");
    }
    v = static_cast<double>(n);
  } else if (!ParseDouble(tok[1], v)) {
    Fail(path, line, "non-numeric value '" + std::string(tok[1]) + "' for header key '" +
                         std::string(tok[0]) + "'");
  }
  if (slot == &h.xll && h.xll.line == 0) h.x_is_center = key == "xllcenter";
  if (slot == &h.yll && h.yll.line == 0) h.y_is_center = key == "yllcenter";
  if (slot == &h.cellsize && v <= 0.0) {
    Fail(path, line, "cellsize must be > 0, got '" + std::string(tok[1]) + "'");
  }
  SetOnce(path, line, key.substr(0, 3) == "xll" ? "xllcorner|xllcenter"
                      : key.substr(0, 3) == "yll" ? "yllcorner|yllcenter"
                                                  : key,
          *slot, v);
}

// Checks the complete header; `line` is where the data starts (or end of file).
void CheckHeader(const std::string& path, std::size_t line, const Header& h) {
  const std::pair<const HeaderValue*, const char*> required[] = {
      {&h.ncols, "ncols"}, {&h.nrows, "nrows"}, {&h.xll, "xllcorner|xllcenter"},
      {&h.yll, "yllcorner|yllcenter"}, {&h.cellsize, "cellsize"}};
  for (const auto& [hv, name] : required) {
    if (hv->line == 0) Fail(path, line, std::string("missing header key '") + name + "'");
  }
  const std::size_t size_line = std::max(h.ncols.line, h.nrows.line);
  if (h.ncols.value < 2.0 || h.nrows.value < 2.0) {
    Fail(path, size_line, "grid must be at least 2 x 2 for bilinear interpolation");
  }
  if (h.ncols.value * h.nrows.value > EsriAsciiDem::kMaxCells) {
    Fail(path, size_line, "ncols * nrows exceeds the cap of 2e8 values");
  }
  // Cell centres must lie on the planet: latitudes within [-90, 90] deg.
  const double y0 = h.yll.value + (h.y_is_center ? 0.0 : 0.5 * h.cellsize.value);
  const double y1 = y0 + (h.nrows.value - 1.0) * h.cellsize.value;
  constexpr double kEps = 1e-9;
  if (y0 < -90.0 - kEps || y1 > 90.0 + kEps) {
    Fail(path, std::max(h.yll.line, h.cellsize.line),
         "cell-centre latitudes span [" + std::to_string(y0) + ", " + std::to_string(y1) +
             "] deg, outside [-90, 90]");
  }
  if (!std::isfinite(y1) ||
      !std::isfinite(h.xll.value + h.ncols.value * h.cellsize.value)) {
    Fail(path, size_line, "grid extent is not finite");
  }
}

}  // namespace

EsriAsciiDem::EsriAsciiDem(EsriAsciiDemConfig config) : config_(std::move(config)) {
  if (!std::isfinite(config_.reference_radius) || config_.reference_radius <= 0.0) {
    throw std::invalid_argument("EsriAsciiDemConfig.reference_radius must be finite and > 0");
  }
  const std::string& path = config_.path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");

  Header h;
  bool in_header = true;
  std::size_t ncols = 0, nrows = 0, rows_read = 0;
  std::size_t lineno = 0;
  std::string text;
  while (std::getline(in, text)) {
    ++lineno;
    const std::vector<std::string_view> tok = Tokenize(text);
    if (tok.empty()) continue;
    if (in_header) {
      double probe = 0.0;
      const bool looks_numeric = ParseDouble(tok[0], probe) ||
                                 (!tok[0].empty() && (std::isdigit(static_cast<unsigned char>(tok[0][0])) ||
                                                      tok[0][0] == '-' || tok[0][0] == '+' || tok[0][0] == '.'));
      if (!looks_numeric) {
        ParseHeaderLine(path, lineno, tok, h);
        continue;
      }
      CheckHeader(path, lineno, h);
      in_header = false;
      ncols = static_cast<std::size_t>(h.ncols.value);
      nrows = static_cast<std::size_t>(h.nrows.value);
      // Grow with the data actually read: a lying header cannot force a huge allocation.
      grid_.values.reserve(std::min<std::size_t>(ncols * nrows, std::size_t{1} << 16));
    }
    if (rows_read == nrows) {
      Fail(path, lineno, "extra data after the " + std::to_string(nrows) + " rows declared by nrows");
    }
    if (tok.size() != ncols) {
      Fail(path, lineno, "data row " + std::to_string(rows_read + 1) + " has " + std::to_string(tok.size()) +
                             " values, expected ncols = " + std::to_string(ncols));
    }
    for (std::size_t col = 0; col < tok.size(); ++col) {
      const std::string_view t = tok[col];
      double v = 0.0;
      if (!ParseDouble(t, v)) {
        Fail(path, lineno, "non-numeric value '" + std::string(t) + "' in data row " +
                               std::to_string(rows_read + 1));
      }
      const bool nodata = h.nodata.line != 0 && v == h.nodata.value;
      if (!nodata && std::abs(v) > kMaxDemHeight) {
        Fail(path, lineno, "data row " + std::to_string(rows_read + 1) + ", column " + std::to_string(col + 1) +
                               ": height " + std::string(t) + " m is more than 100 km from the reference radius "
                               "(no planetary surface is; wrong units, or a fill value not declared as NODATA_value?)");
      }
      grid_.values.push_back(v);
    }
    ++rows_read;
  }
  if (in.bad()) {
    if (lineno == 0) throw std::runtime_error(path + ": cannot read file (not a regular file?)");
    Fail(path, lineno + 1, "read error");
  }
  if (in_header) {
    CheckHeader(path, lineno + 1, h);  // reports the first missing key
    Fail(path, lineno + 1, "truncated file: no data rows (expected " +
                               std::to_string(static_cast<std::size_t>(h.nrows.value)) + ")");
  }
  if (rows_read < nrows) {
    Fail(path, lineno + 1, "truncated file: expected " + std::to_string(nrows) + " data rows, found " +
                               std::to_string(rows_read));
  }

  grid_.ncols = ncols;
  grid_.nrows = nrows;
  grid_.cellsize = h.cellsize.value;
  x0_deg_ = h.xll.value + (h.x_is_center ? 0.0 : 0.5 * grid_.cellsize);
  y0_deg_ = h.yll.value + (h.y_is_center ? 0.0 : 0.5 * grid_.cellsize);
  grid_.xllcorner = x0_deg_ - 0.5 * grid_.cellsize;
  grid_.yllcorner = y0_deg_ - 0.5 * grid_.cellsize;
  if (h.nodata.line != 0) grid_.nodata_value = h.nodata.value;
}

double EsriAsciiDem::At(std::size_t col, std::size_t row_from_south) const {
  return grid_.values[(grid_.nrows - 1 - row_from_south) * grid_.ncols + col];
}

TerrainAnswer EsriAsciiDem::Query(const TerrainQuery& q) const {
  if (!std::isfinite(q.lat) || !std::isfinite(q.lon)) return InvalidAnswer();
  const double cs = grid_.cellsize;
  const double nx = static_cast<double>(grid_.ncols - 1);
  const double ny = static_cast<double>(grid_.nrows - 1);
  constexpr double kTol = 1e-9;  // [cells] tolerance on the outer edges

  const double fy = (q.lat * kRadToDeg - y0_deg_) / cs;
  if (!(fy >= -kTol && fy <= ny + kTol)) return InvalidAnswer();
  const double lon_deg = q.lon * kRadToDeg;
  double fx = std::numeric_limits<double>::quiet_NaN();
  for (const double shift : {0.0, 360.0, -360.0}) {
    const double f = (lon_deg + shift - x0_deg_) / cs;
    if (f >= -kTol && f <= nx + kTol) {
      fx = f;
      break;
    }
  }
  if (std::isnan(fx)) return InvalidAnswer();
  fx = std::clamp(fx, 0.0, nx);
  const double fyc = std::clamp(fy, 0.0, ny);

  const auto i0 = std::min(static_cast<std::size_t>(fx), grid_.ncols - 2);
  const auto k0 = std::min(static_cast<std::size_t>(fyc), grid_.nrows - 2);
  const double tx = fx - static_cast<double>(i0);
  const double ty = fyc - static_cast<double>(k0);
  const double z00 = At(i0, k0), z10 = At(i0 + 1, k0), z01 = At(i0, k0 + 1), z11 = At(i0 + 1, k0 + 1);
  if (grid_.nodata_value) {
    const double nd = *grid_.nodata_value;
    if (z00 == nd || z10 == nd || z01 == nd || z11 == nd) return InvalidAnswer();
  }
  const double height = (1.0 - tx) * (1.0 - ty) * z00 + tx * (1.0 - ty) * z10 +
                        (1.0 - tx) * ty * z01 + tx * ty * z11;
  // Gradient in metres of height per cell, then per radian, then per metre.
  const double dz_dfx = (1.0 - ty) * (z10 - z00) + ty * (z11 - z01);
  const double dz_dfy = (1.0 - tx) * (z01 - z00) + tx * (z11 - z10);
  const double per_rad = kRadToDeg / cs;
  const double radius = config_.reference_radius;
  const double cos_lat = std::max(std::cos(q.lat), 1e-12);
  const double dz_dn = dz_dfy * per_rad / radius;
  const double dz_de = dz_dfx * per_rad / (radius * cos_lat);
  const Vec3 n_L = Vec3(-dz_dn, -dz_de, -1.0).normalized();  // NED, pointing up
  return TerrainAnswer{height, RotationPL(q.lat, q.lon) * n_L, true};
}

std::string EsriAsciiDem::Describe() const {
  std::ostringstream os;
  os << "EsriAsciiDem(" << config_.path << ", " << grid_.ncols << " x " << grid_.nrows
     << ", lon [" << x0_deg_ << ", " << x0_deg_ + static_cast<double>(grid_.ncols - 1) * grid_.cellsize
     << "] deg, lat [" << y0_deg_ << ", " << y0_deg_ + static_cast<double>(grid_.nrows - 1) * grid_.cellsize
     << "] deg, cellsize " << grid_.cellsize << " deg)";
  return os.str();
}

void EsriAsciiDem::WriteEsriAsciiDem(const std::string& path, const EsriGrid& grid) {
  if (grid.values.size() != grid.ncols * grid.nrows) {
    throw std::invalid_argument("WriteEsriAsciiDem: values.size() != ncols * nrows");
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open file for writing");
  out.precision(17);
  out << "ncols " << grid.ncols << "\n"
      << "nrows " << grid.nrows << "\n"
      << "xllcorner " << grid.xllcorner << "\n"
      << "yllcorner " << grid.yllcorner << "\n"
      << "cellsize " << grid.cellsize << "\n";
  if (grid.nodata_value) out << "NODATA_value " << *grid.nodata_value << "\n";
  for (std::size_t r = 0; r < grid.nrows; ++r) {
    for (std::size_t c = 0; c < grid.ncols; ++c) {
      out << (c ? " " : "") << grid.values[r * grid.ncols + c];
    }
    out << "\n";
  }
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace edl::terrain
