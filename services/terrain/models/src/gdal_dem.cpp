#include "edl/terrain/gdal_dem.hpp"

#include <cpl_error.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace edl::terrain {
namespace {

constexpr double kMinCellRad = 1e-9;  // [rad] the finest DEM cell accepted (see GdalDem::GdalDem)

void RegisterOnce() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// Silences GDAL's stderr output on this thread while alive and keeps the
// last error message for our exceptions.
class QuietErrors {
 public:
  QuietErrors() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietErrors() { CPLPopErrorHandler(); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  static std::string Last() {
    const char* m = CPLGetLastErrorMsg();
    return (m != nullptr && *m != '\0') ? std::string(" (GDAL: ") + m + ")" : std::string();
  }
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what + QuietErrors::Last());
}

struct DatasetCloser {
  GDALDatasetH h{nullptr};
  ~DatasetCloser() {
    if (h != nullptr) GDALClose(h);
  }
};

struct SrsCloser {
  OGRSpatialReferenceH h{nullptr};
  ~SrsCloser() {
    if (h != nullptr) OSRDestroySpatialReference(h);
  }
};

}  // namespace

GdalDem::GdalDem(GdalDemConfig config) : config_(std::move(config)) {
  const std::string& path = config_.path;
  if (!std::isfinite(config_.reference_radius) || config_.reference_radius <= 0.0) {
    throw std::invalid_argument("GdalDem: reference_radius must be finite and > 0");
  }
  if (!std::isfinite(config_.pyramid.base_step) || config_.pyramid.base_step <= 0.0) {
    throw std::invalid_argument("GdalDem: pyramid.base_step must be finite and > 0");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": no such file");
  }
  RegisterOnce();
  QuietErrors quiet;
  DatasetCloser ds;
  // Only the formats planetary DEMs come in: GDAL's other drivers include
  // ones that allocate from a header alone (found by edl_fuzz_gdal_dem: a
  // 237-byte CTABLE V2 file cost 250 MB and seconds; a 22-byte netCDF file
  // made libnetcdf ask for 9.3 GB) or open other files (VRT), none of which a
  // DEM needs.
  static const char* const kDemDrivers[] = {"GTiff", "COG", "PDS", "PDS4", "ISIS2", "ISIS3", "VICAR", "AAIGrid",
                                            "EHdr", "ENVI", "HFA", "USGSDEM", "GSBG", "GS7BG", nullptr};
  ds.h = GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDemDrivers, nullptr, nullptr);
  if (ds.h == nullptr) {
    Fail(path, "not a DEM raster GDAL can open (unknown or unaccepted format, or a corrupt header; accepted: GeoTIFF, "
               "COG, PDS, PDS4, ISIS2/3, VICAR, ESRI ASCII and BIL/ENVI/ERDAS grids, USGS DEM, Surfer)");
  }
  if (GDALGetRasterCount(ds.h) < 1) Fail(path, "no raster band");
  const int nx = GDALGetRasterXSize(ds.h), ny = GDALGetRasterYSize(ds.h);
  if (nx < 2 || ny < 2) Fail(path, "raster must be at least 2 x 2");
  if (static_cast<double>(nx) * static_cast<double>(ny) > config_.max_cells) {
    Fail(path, "raster of " + std::to_string(nx) + " x " + std::to_string(ny) + " exceeds max_cells");
  }
  double gt[6];
  if (GDALGetGeoTransform(ds.h, gt) != CE_None) Fail(path, "no geotransform (georeferencing) in the file");
  if (gt[2] != 0.0 || gt[4] != 0.0) Fail(path, "rotated geotransform not supported (must be north-up)");
  if (!(gt[1] > 0.0) || gt[5] == 0.0 || !std::isfinite(gt[0]) || !std::isfinite(gt[3]) || !std::isfinite(gt[5])) {
    Fail(path, "geotransform pixel size must be > 0 in x and non-zero in y");
  }
  // Georeferencing: map pixel-centre x, y to lon, lat [rad], both linear.
  double lon_a = 0.0, lon_b = 0.0, lat_a = 0.0, lat_b = 0.0;  // lon = lon_a + lon_b * x, ...
  std::string georef = "geographic deg";
  const char* wkt = GDALGetProjectionRef(ds.h);
  if (wkt == nullptr || *wkt == '\0') {
    lon_b = lat_b = kDegToRad;
  } else {
    SrsCloser srs;
    srs.h = OSRNewSpatialReference(nullptr);
    char* w = const_cast<char*>(wkt);
    if (OSRImportFromWkt(srs.h, &w) != OGRERR_NONE) Fail(path, "unreadable spatial reference");
    if (OSRIsGeographic(srs.h) != 0) {
      const double unit = OSRGetAngularUnits(srs.h, nullptr);  // radians per unit
      lon_b = lat_b = unit > 0.0 ? unit : kDegToRad;
    } else if (OSRIsProjected(srs.h) != 0) {
      const char* proj = OSRGetAttrValue(srs.h, "PROJECTION", 0);
      const std::string name = proj != nullptr ? proj : "";
      if (name != SRS_PT_EQUIRECTANGULAR && name != "Equidistant_Cylindrical" && name != "Plate_Carree") {
        Fail(path, "unsupported projection '" + name + "' (accepted: geographic lat/lon, Equirectangular)");
      }
      OGRErr e = OGRERR_NONE;
      const double rs = OSRGetSemiMajor(srs.h, &e);
      const double lat_ts = OSRGetProjParm(srs.h, SRS_PP_STANDARD_PARALLEL_1, 0.0, nullptr) * kDegToRad;
      const double lon0 = OSRGetProjParm(srs.h, SRS_PP_CENTRAL_MERIDIAN, 0.0, nullptr) * kDegToRad;
      const double lat0 = OSRGetProjParm(srs.h, SRS_PP_LATITUDE_OF_ORIGIN, 0.0, nullptr) * kDegToRad;
      const double fe = OSRGetProjParm(srs.h, SRS_PP_FALSE_EASTING, 0.0, nullptr);
      const double fn = OSRGetProjParm(srs.h, SRS_PP_FALSE_NORTHING, 0.0, nullptr);
      const double unit = OSRGetLinearUnits(srs.h, nullptr);  // metres per unit
      if (e != OGRERR_NONE || !(rs > 0.0) || !(unit > 0.0) || std::cos(lat_ts) <= 1e-6) {
        Fail(path, "equirectangular projection with an unusable radius, unit or standard parallel");
      }
      lon_b = unit / (rs * std::cos(lat_ts));
      lon_a = lon0 - fe * lon_b;
      lat_b = unit / rs;
      lat_a = lat0 - fn * lat_b;
      georef = "equirectangular R=" + std::to_string(rs) + " m";
    } else {
      Fail(path, "spatial reference is neither geographic nor projected");
    }
  }
  rows_ = static_cast<std::size_t>(ny);
  cols_ = static_cast<std::size_t>(nx);
  lon0_ = lon_a + lon_b * (gt[0] + 0.5 * gt[1]);
  dlon_ = lon_b * gt[1];
  lat0_ = lat_a + lat_b * (gt[3] + 0.5 * gt[5]);
  dlat_ = lat_b * gt[5];
  if (!std::isfinite(lat0_) || !std::isfinite(lon0_) || std::abs(lat0_) > kPi ||
      std::abs(lat0_ + dlat_ * static_cast<double>(ny - 1)) > kPi) {
    Fail(path, "georeferencing gives latitudes outside [-180, 180] deg (wrong units?)");
  }
  // A cell below 1e-9 rad (3 mm on Mars) is no DEM: the height gradients
  // (and the surface normal) over it would overflow. More than a full turn of
  // longitude would make a point fall in two places of the grid.
  if (!(std::abs(dlat_) >= kMinCellRad) || !(std::abs(dlon_) >= kMinCellRad) || !std::isfinite(dlon_) ||
      std::abs(dlon_) * static_cast<double>(nx - 1) > 2.0 * kPi + 1e-9) {
    Fail(path, "georeferencing gives cells of " + std::to_string(dlat_ / kDegToRad) + " x " +
                   std::to_string(dlon_ / kDegToRad) + " deg: each must be at least " +
                   std::to_string(kMinCellRad / kDegToRad) + " deg and the grid at most 360 deg of longitude");
  }

  GDALRasterBandH band = GDALGetRasterBand(ds.h, 1);
  if (band == nullptr) Fail(path, "cannot access band 1");
  values_.resize(rows_ * cols_);
  CPLErrorReset();
  if (GDALRasterIO(band, GF_Read, 0, 0, nx, ny, values_.data(), nx, ny, GDT_Float32, 0, 0) != CE_None ||
      CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal) {
    Fail(path, "cannot read the raster data (corrupt or truncated file)");
  }
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  const auto nodata_f = static_cast<float>(nodata);
  int has_scale = 0, has_offset = 0;
  const double scale = GDALGetRasterScale(band, &has_scale);
  const double offset = GDALGetRasterOffset(band, &has_offset);
  const bool rescale = (has_scale != 0 && scale != 1.0) || (has_offset != 0 && offset != 0.0);
  for (std::size_t i = 0; i < values_.size(); ++i) {
    float& v = values_[i];
    // NaN is a float raster's own "no data"; an infinity or a height beyond
    // kMaxDemHeight (after scale and offset) is no surface at all.
    if (std::isnan(v) || (has_nodata != 0 && v == nodata_f)) {
      v = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const double h = rescale ? static_cast<double>(v) * (has_scale != 0 ? scale : 1.0) + (has_offset != 0 ? offset : 0.0)
                             : static_cast<double>(v);
    if (!(std::abs(h) <= kMaxDemHeight)) {
      Fail(path, "row " + std::to_string(i / cols_) + ", column " + std::to_string(i % cols_) + " (from 0, top left): height " +
                     std::to_string(h) + " m is more than 100 km from the reference radius (no planetary surface is; "
                     "wrong units or scale, or a fill value not declared as nodata?)");
    }
    v = static_cast<float>(h);
  }
  describe_ = "GdalDem(" + path + ", " + std::to_string(cols_) + " x " + std::to_string(rows_) + ", " + georef + ")";
}

double GdalDem::Bilinear(double lat, double lon, double* dh_dlat, double* dh_dlon) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(lat) || !std::isfinite(lon)) return nan;
  const double fr = (lat - lat0_) / dlat_;
  if (!(fr >= 0.0) || fr > static_cast<double>(rows_ - 1)) return nan;
  const double lmax = static_cast<double>(cols_ - 1);
  double fc = nan;
  for (const double shift : {0.0, 2.0 * kPi, -2.0 * kPi}) {
    const double c = (lon + shift - lon0_) / dlon_;
    if (c >= 0.0 && c <= lmax) {
      fc = c;
      break;
    }
  }
  if (!std::isfinite(fc)) return nan;
  const std::size_t r = std::min(static_cast<std::size_t>(fr), rows_ - 2);
  const std::size_t c = std::min(static_cast<std::size_t>(fc), cols_ - 2);
  const double tr = fr - static_cast<double>(r), tc = fc - static_cast<double>(c);
  const double h00 = At(r, c), h01 = At(r, c + 1), h10 = At(r + 1, c), h11 = At(r + 1, c + 1);
  if (std::isnan(h00) || std::isnan(h01) || std::isnan(h10) || std::isnan(h11)) return nan;
  if (dh_dlat != nullptr) {
    *dh_dlat = ((1.0 - tc) * (h10 - h00) + tc * (h11 - h01)) / dlat_;
    *dh_dlon = ((1.0 - tr) * (h01 - h00) + tr * (h11 - h10)) / dlon_;
  }
  return (1.0 - tr) * ((1.0 - tc) * h00 + tc * h01) + tr * ((1.0 - tc) * h10 + tc * h11);
}

TerrainAnswer GdalDem::Query(const TerrainQuery& q) const {
  double gn = 0.0, ge = 0.0;
  const double h = Bilinear(q.lat, q.lon, &gn, &ge);
  if (std::isnan(h)) return InvalidAnswer();
  const double rad = config_.reference_radius;
  const double dz_dn = gn / rad;
  const double dz_de = ge / (rad * std::max(std::cos(q.lat), 1e-12));
  const Vec3 n_L = Vec3(-dz_dn, -dz_de, -1.0).normalized();  // NED, pointing up
  return TerrainAnswer{h, RotationPL(q.lat, q.lon) * n_L, true};
}

std::string GdalDem::Describe() const { return describe_; }

Patch GdalDem::Generate(const PatchKey& key) const {
  if (key.level < 0 || key.level > config_.pyramid.max_level || key.rows <= 0 || key.cols <= 0 ||
      static_cast<std::int64_t>(key.rows) * key.cols > (std::int64_t{1} << 26)) {
    throw std::invalid_argument("GdalDem::Generate: bad patch key (level, rows or cols)");
  }
  Patch p;
  p.key = key;
  p.step = LevelStep(config_.pyramid, key.level);
  p.height.resize(static_cast<std::size_t>(key.rows) * static_cast<std::size_t>(key.cols));
  std::size_t n = 0;
  for (std::int32_t r = 0; r < key.rows; ++r) {
    const double lat = static_cast<double>(key.row0 + r) * p.step - kPi / 2.0;
    for (std::int32_t c = 0; c < key.cols; ++c) {
      const double lon = static_cast<double>(key.col0 + c) * p.step - kPi;
      p.height[n++] = static_cast<float>(Bilinear(lat, lon, nullptr, nullptr));
    }
  }
  return p;
}

void WriteGeoTiff(const std::string& path, const GeoTiffGrid& g) {
  if (g.rows < 2 || g.cols < 2 || g.values.size() != g.rows * g.cols || !(g.cell_deg > 0.0) ||
      g.rows > (std::size_t{1} << 30) || g.cols > (std::size_t{1} << 30)) {
    throw std::invalid_argument("WriteGeoTiff: inconsistent grid (rows, cols >= 2, values = rows * cols, cell_deg > 0)");
  }
  RegisterOnce();
  QuietErrors quiet;
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  if (drv == nullptr) Fail(path, "GDAL has no GTiff driver");
  const int nx = static_cast<int>(g.cols), ny = static_cast<int>(g.rows);
  GDALDatasetH ds = GDALCreate(drv, path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  if (ds == nullptr) Fail(path, "cannot create GeoTIFF");
  DatasetCloser closer;
  closer.h = ds;
  double gt[6] = {g.west_deg, g.cell_deg, 0.0, g.north_deg, 0.0, -g.cell_deg};
  if (GDALSetGeoTransform(ds, gt) != CE_None) Fail(path, "cannot set geotransform");
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  if (g.has_nodata && GDALSetRasterNoDataValue(band, g.nodata) != CE_None) Fail(path, "cannot set nodata");
  if (GDALRasterIO(band, GF_Write, 0, 0, nx, ny, const_cast<float*>(g.values.data()), nx, ny, GDT_Float32, 0, 0) !=
      CE_None) {
    Fail(path, "cannot write raster data");
  }
  GDALFlushCache(ds);
  if (CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal) Fail(path, "write failed");
}

}  // namespace edl::terrain
