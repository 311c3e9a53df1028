// GDAL DEMs: GeoTIFF round trip (GTiff driver), projected equirectangular
// georeferencing, nodata, other GDAL formats, clear errors for missing,
// corrupt and truncated files; an enhanced DEM averaged back.
#include <gtest/gtest.h>

#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "edl/terrain/esri_ascii_dem.hpp"
#include "edl/test_util.hpp"
#include "edl/terrain/gdal_dem.hpp"
#include "edl/terrain/reference_surface.hpp"
#include "edl/terrain/synthetic_terrain.hpp"

namespace edl::terrain {
namespace {

namespace fs = std::filesystem;
constexpr double kR = 3389.5e3;

GdalDemConfig Cfg(const std::string& path) {
  GdalDemConfig c;
  c.path = path;
  return c;
}

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() /
                     ("edl_gdal_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// h = 100 + 2 lat_deg + 3 lon_deg at pixel centres, 40 x 30 pixels of 0.01 deg,
// NW corner at (-33.3 E, 19.2 N).
GeoTiffGrid PlaneGrid() {
  GeoTiffGrid g;
  g.rows = 30;
  g.cols = 40;
  g.west_deg = -33.3;
  g.north_deg = 19.2;
  g.cell_deg = 0.01;
  g.values.resize(g.rows * g.cols);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double lat = g.north_deg - (static_cast<double>(r) + 0.5) * g.cell_deg;
      const double lon = g.west_deg + (static_cast<double>(c) + 0.5) * g.cell_deg;
      g.values[r * g.cols + c] = static_cast<float>(100.0 + 2.0 * lat + 3.0 * lon);
    }
  }
  return g;
}

// A PDS/MOLA-style DEM: equirectangular on a sphere of radius rs, metres,
// 20 x 10 pixels of 500 m, NW corner at (-33.3 E, 19.2 N), h = 7 + col.
void WriteEqcTiff(const std::string& path, double rs, double lat_ts) {
  GDALAllRegister();
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  GDALDatasetH ds = GDALCreate(drv, path.c_str(), 20, 10, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRSetGeogCS(srs, "Mars 2000", "D_Mars_2000", "Mars_2000_IAU_IAG", rs, 0.0, "Reference_Meridian", 0.0, "Degree",
               0.0174532925199433);
  OSRSetEquirectangular2(srs, 0.0, 0.0, lat_ts, 0.0, 0.0);
  char* wkt = nullptr;
  OSRExportToWkt(srs, &wkt);
  GDALSetProjection(ds, wkt);
  CPLFree(wkt);
  OSRDestroySpatialReference(srs);
  const double x0 = rs * std::cos(lat_ts * kDegToRad) * (-33.3 * kDegToRad), y0 = rs * 19.2 * kDegToRad;
  double gt[6] = {x0, 500.0, 0.0, y0, 0.0, -500.0};
  GDALSetGeoTransform(ds, gt);
  std::vector<float> v(200);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 7.0f + static_cast<float>(i % 20);
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, 20, 10, v.data(), 20, 10, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
}

double Plane(double lat_deg, double lon_deg) { return 100.0 + 2.0 * lat_deg + 3.0 * lon_deg; }

std::string ErrorOf(const std::string& path) {
  try {
    GdalDem dem(Cfg(path));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(GdalDem, GeoTiffRoundTrip) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "plane.tif").string();
  const GeoTiffGrid g = PlaneGrid();
  WriteGeoTiff(path, g);
  const GdalDem dem(Cfg(path));
  ASSERT_EQ(dem.rows(), 30u);
  ASSERT_EQ(dem.cols(), 40u);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) ASSERT_EQ(dem.At(r, c), g.values[r * g.cols + c]);
  }
  // Pixel-is-area: centre of pixel (0, 0) at (19.195 N, -33.295 E).
  EXPECT_NEAR(dem.RowLat(0) * kRadToDeg, 19.195, 1e-12);
  EXPECT_NEAR(dem.ColLon(0) * kRadToDeg, -33.295, 1e-12);
  EXPECT_NEAR(dem.RowLat(29) * kRadToDeg, 19.195 - 0.29, 1e-12);
  // Bilinear reproduces the plane between centres (float data: 1e-4 m).
  for (double lat : {19.19, 19.0123, 18.9051}) {
    for (double lon : {-33.29, -33.1011, -32.9051}) {
      const TerrainAnswer a = dem.Query(TerrainQuery{lat * kDegToRad, lon * kDegToRad});
      ASSERT_TRUE(a.valid) << lat << " " << lon;
      EXPECT_NEAR(a.height, Plane(lat, lon), 2e-4);
      // Normal: up, tilted against the gradient (north 2 m/deg, east 3 m/deg).
      const double sn = 2.0 / (kR * kDegToRad), se = 3.0 / (kR * std::cos(lat * kDegToRad) * kDegToRad);
      const Vec3 n_L = Vec3(-sn, -se, -1.0).normalized();
      EXPECT_LT((a.normal_P - RotationPL(lat * kDegToRad, lon * kDegToRad) * n_L).norm(), 1e-6);
    }
  }
  // Outside the outermost centres: invalid.
  EXPECT_FALSE(dem.Query(TerrainQuery{19.199 * kDegToRad, -33.1 * kDegToRad}).valid);
  EXPECT_FALSE(dem.Query(TerrainQuery{19.0 * kDegToRad, -33.299 * kDegToRad}).valid);
  // Longitude wrap: -33.1 E == 326.9 E.
  EXPECT_TRUE(dem.Query(TerrainQuery{19.0 * kDegToRad, 326.9 * kDegToRad}).valid);
  // As a PatchGenerator: samples at grid points equal Query.
  const PyramidConfig pyr;
  const int level = 4;
  const double st = LevelStep(pyr, level);
  const auto r0 = static_cast<std::int64_t>(std::ceil((18.95 * kDegToRad + kPi / 2) / st));
  const auto c0 = static_cast<std::int64_t>(std::ceil((-33.2 * kDegToRad + kPi) / st));
  const Patch p = dem.Generate(PatchKey{level, r0, c0, 8, 8});
  for (std::int32_t r = 0; r < 8; ++r) {
    for (std::int32_t c = 0; c < 8; ++c) {
      const double lat = static_cast<double>(r0 + r) * st - kPi / 2, lon = static_cast<double>(c0 + c) * st - kPi;
      EXPECT_NEAR(p.At(r, c), Plane(lat * kRadToDeg, lon * kRadToDeg), 2e-4);
    }
  }
  fs::remove_all(dir);
}

// Issue 19: absurd heights (an infinity, 200 km) are refused naming the
// sample, not loaded as terrain the vehicle touches down on at step 0.
TEST(GdalDemOffNominal, AbsurdHeightNamesRowAndColumn) {
  const fs::path dir = TempDir();
  for (const float bad : {std::numeric_limits<float>::infinity(), -2e5f, 3.4e38f}) {
    const std::string path = (dir / "absurd.tif").string();
    GeoTiffGrid g = PlaneGrid();
    g.values[3 * g.cols + 7] = bad;
    WriteGeoTiff(path, g);
    const std::string err = edl::test::ThrownMessage<std::runtime_error>([&] { GdalDem dem(Cfg(path)); });
    EXPECT_NE(err.find(path + ": row 3, column 7 (from 0, top left): height "), std::string::npos) << bad << ": " << err;
    EXPECT_NE(err.find("m is more than 100 km from the reference radius"), std::string::npos) << err;
  }
  // NaN stays "no data", as in any float raster.
  const std::string path = (dir / "nan.tif").string();
  GeoTiffGrid g = PlaneGrid();
  g.values[3 * g.cols + 7] = std::numeric_limits<float>::quiet_NaN();
  WriteGeoTiff(path, g);
  EXPECT_TRUE(std::isnan(GdalDem(Cfg(path)).At(3, 7)));
  fs::remove_all(dir);
}

// Found by edl_fuzz_gdal_dem (fuzz/corpus/gdal_dem/tiny_cell.tif): a
// geotransform with a vanishing pixel size gave "valid" answers whose surface
// normal was NaN (the height gradient over the cell overflowed).
TEST(GdalDemOffNominal, VanishingCellIsRefused) {
  const fs::path dir = TempDir();
  for (const double cell_deg : {1e-300, 1e-12}) {
    const std::string path = (dir / "tiny.tif").string();
    GeoTiffGrid g = PlaneGrid();
    g.cell_deg = cell_deg;
    WriteGeoTiff(path, g);
    const std::string err = edl::test::ThrownMessage<std::runtime_error>([&] { GdalDem dem(Cfg(path)); });
    EXPECT_NE(err.find(path + ": georeferencing gives cells of "), std::string::npos) << cell_deg << ": " << err;
    EXPECT_NE(err.find("each must be at least"), std::string::npos) << err;
  }
  // A grid wider than a full turn of longitude.
  const std::string path = (dir / "wide.tif").string();
  GeoTiffGrid g;
  g.rows = 2;
  g.cols = 40;
  g.west_deg = -180.0;
  g.north_deg = 5.0;
  g.cell_deg = 10.0;  // 39 cells: 390 deg
  g.values.assign(g.rows * g.cols, 100.0f);
  WriteGeoTiff(path, g);
  const std::string err = edl::test::ThrownMessage<std::runtime_error>([&] { GdalDem dem(Cfg(path)); });
  EXPECT_NE(err.find("at most 360 deg of longitude"), std::string::npos) << err;
  fs::remove_all(dir);
}

// Found by edl_fuzz_gdal_dem (fuzz/corpus/gdal_dem/ctable_header.bin): a
// 237-byte CTABLE V2 grid-shift header made GDAL allocate 250 MB. Formats
// that are no DEM are refused.
TEST(GdalDemOffNominal, NonDemFormatIsRefused) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "shift.ct2").string();
  {
    std::ofstream f(path, std::ios::binary);
    f << "CTABLE V2";
    f << std::string(160 - 9, '\0');
  }
  const std::string err = edl::test::ThrownMessage<std::runtime_error>([&] { GdalDem dem(Cfg(path)); });
  EXPECT_NE(err.find(path + ": not a DEM raster GDAL can open"), std::string::npos) << err;
  // fuzz/corpus/gdal_dem/netcdf_header.nc: 22 bytes for which libnetcdf asked 9.3 GB.
  const std::string nc = (dir / "x.nc").string();
  {
    std::ofstream f(nc, std::ios::binary);
    const unsigned char b[] = {0x43, 0x44, 0x46, 0x02, 0xb3, 0x30, 0xc6, 0x00, 0x00, 0x00, 0x00,
                               0x0a, 0x45, 0x4e, 0x44, 0x0a, 0x00, 0x00, 0x00, 0x16, 0x2a, 0x56};
    f.write(reinterpret_cast<const char*>(b), sizeof b);
  }
  const std::string err_nc = edl::test::ThrownMessage<std::runtime_error>([&] { GdalDem dem(Cfg(nc)); });
  EXPECT_NE(err_nc.find(nc + ": not a DEM raster GDAL can open"), std::string::npos) << err_nc;
  fs::remove_all(dir);
}

TEST(GdalDem, NodataIsInvalid) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "hole.tif").string();
  GeoTiffGrid g = PlaneGrid();
  g.has_nodata = true;
  g.nodata = -32768.0;
  g.values[10 * g.cols + 20] = -32768.0f;
  WriteGeoTiff(path, g);
  const GdalDem dem(Cfg(path));
  EXPECT_TRUE(std::isnan(dem.At(10, 20)));
  const double lat = dem.RowLat(10.5), lon = dem.ColLon(19.5);
  EXPECT_FALSE(dem.Query(TerrainQuery{lat, lon}).valid);                           // touches the hole
  EXPECT_TRUE(dem.Query(TerrainQuery{dem.RowLat(5.5), dem.ColLon(5.5)}).valid);   // far from it
  fs::remove_all(dir);
}

TEST(GdalDem, ProjectedEquirectangularInMetres) {
  // A PDS/MOLA-style DEM: equirectangular on a 3396.19 km sphere, metres.
  const fs::path dir = TempDir();
  const std::string path = (dir / "eqc.tif").string();
  const double rs = 3396190.0, lat_ts = 10.0;
  WriteEqcTiff(path, rs, lat_ts);
  const GdalDem dem(Cfg(path));
  EXPECT_NEAR(dem.RowLat(0), 19.2 * kDegToRad - 250.0 / rs, 1e-12);
  EXPECT_NEAR(dem.ColLon(0), -33.3 * kDegToRad + 250.0 / (rs * std::cos(lat_ts * kDegToRad)), 1e-12);
  EXPECT_NEAR(dem.RowLat(1) - dem.RowLat(0), -500.0 / rs, 1e-15);
  EXPECT_NE(dem.Describe().find("equirectangular"), std::string::npos);
  EXPECT_EQ(dem.At(4, 3), 10.0f);
  fs::remove_all(dir);
}

TEST(GdalDem, ReadsOtherGdalFormats) {
  // ESRI ASCII (written by the existing writer) and PDS4 (GDAL's PDS4
  // driver) read through GDAL give the same heights as the GeoTIFF.
  const fs::path dir = TempDir();
  EsriGrid e;
  e.ncols = 4;
  e.nrows = 3;
  e.xllcorner = 10.0;
  e.yllcorner = -5.0;
  e.cellsize = 0.5;
  e.values = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const std::string asc = (dir / "g.asc").string();
  EsriAsciiDem::WriteEsriAsciiDem(asc, e);
  const GdalDem a(Cfg(asc));
  ASSERT_EQ(a.rows(), 3u);
  EXPECT_EQ(a.At(0, 0), 1.0f);
  EXPECT_EQ(a.At(2, 3), 12.0f);
  EXPECT_NEAR(a.RowLat(0) * kRadToDeg, -5.0 + 1.25, 1e-12);
  EXPECT_NEAR(a.ColLon(0) * kRadToDeg, 10.25, 1e-12);

  const std::string tif = (dir / "p.tif").string();
  WriteEqcTiff(tif, 3396190.0, 0.0);
  GDALAllRegister();
  GDALDriverH pds4 = GDALGetDriverByName("PDS4");
  if (pds4 == nullptr) GTEST_SKIP() << "GDAL built without the PDS4 driver";
  const std::string xml = (dir / "p.xml").string();
  CPLPushErrorHandler(CPLQuietErrorHandler);  // PDS4 template warnings
  GDALDatasetH src = GDALOpen(tif.c_str(), GA_ReadOnly);
  GDALDatasetH out = GDALCreateCopy(pds4, xml.c_str(), src, FALSE, nullptr, nullptr, nullptr);
  GDALClose(src);
  if (out != nullptr) GDALClose(out);
  CPLPopErrorHandler();
  ASSERT_NE(out, nullptr);
  const GdalDem p(Cfg(xml));
  const GdalDem t(Cfg(tif));
  ASSERT_EQ(p.rows(), t.rows());
  ASSERT_EQ(p.cols(), t.cols());
  for (std::size_t r = 0; r < t.rows(); r += 3) {
    for (std::size_t c = 0; c < t.cols(); c += 3) EXPECT_EQ(p.At(r, c), t.At(r, c));
  }
  EXPECT_NEAR(p.RowLat(3), t.RowLat(3), 1e-9);
  EXPECT_NEAR(p.ColLon(3), t.ColLon(3), 1e-9);
  fs::remove_all(dir);
}

TEST(GdalDem, EnhancedDemAveragedBackReproducesTheDem) {
  // The GeoTIFF DEM sampled at level 6 (16 m ... here ~16 m spacing) refined
  // to level 10: every coarse cell's trapezoid mean = mean of its corners.
  const fs::path dir = TempDir();
  const std::string path = (dir / "dem.tif").string();
  GeoTiffGrid g = PlaneGrid();
  for (std::size_t i = 0; i < g.values.size(); ++i) g.values[i] += static_cast<float>(30.0 * std::sin(0.37 * static_cast<double>(i)));
  WriteGeoTiff(path, g);
  const auto dem = std::make_shared<GdalDem>(Cfg(path));
  SynthCommon sc;
  EnhancedConfig ec;
  ec.coarse_level = 6;
  ec.sigma0 = 30.0;
  const EnhancedTerrain e(sc, dem, ec);
  const int lc = 6, level = 10, f = 16;
  const double st = LevelStep(PyramidConfig{}, lc);
  const auto R0 = static_cast<std::int64_t>(std::ceil((19.0 * kDegToRad + kPi / 2) / st));
  const auto C0 = static_cast<std::int64_t>(std::ceil((-33.2 * kDegToRad + kPi) / st));
  const Patch cp = dem->Generate(PatchKey{lc, R0, C0, 5, 5});
  const Patch fp = e.Generate(PatchKey{level, R0 * f, C0 * f, 4 * f + 1, 4 * f + 1});
  for (std::int32_t I = 0; I < 4; ++I) {
    for (std::int32_t J = 0; J < 4; ++J) {
      double s = 0.0, w = 0.0;
      for (std::int32_t a = 0; a <= f; ++a) {
        for (std::int32_t b = 0; b <= f; ++b) {
          const double wt = ((a == 0 || a == f) ? 0.5 : 1.0) * ((b == 0 || b == f) ? 0.5 : 1.0);
          s += wt * fp.At(I * f + a, J * f + b);
          w += wt;
        }
      }
      const double corners = 0.25 * (static_cast<double>(cp.At(I, J)) + cp.At(I, J + 1) + cp.At(I + 1, J) + cp.At(I + 1, J + 1));
      EXPECT_NEAR(s / w, corners, 1e-3);
      EXPECT_EQ(fp.At(I * f, J * f), cp.At(I, J));
    }
  }
  fs::remove_all(dir);
}

TEST(GdalDem, CompositeOverDemAndDemAsReference) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "dem.tif").string();
  GeoTiffGrid g = PlaneGrid();
  g.has_nodata = true;
  g.nodata = -1e4;
  g.values[0] = -1e4f;  // a hole in the NW corner
  WriteGeoTiff(path, g);
  const auto dem = std::make_shared<GdalDem>(Cfg(path));
  // Composite over a DEM = enhanced DEM + craters (rocks off), layer seeds as documented.
  CompositeConfig cfg;
  cfg.common.seed = 3;
  cfg.rocks = false;
  cfg.enhanced.coarse_level = 6;
  const CompositeTerrain comp(cfg, dem);
  SynthCommon ce = cfg.common, cc = cfg.common;
  ce.seed = LayerSeed(3, 1);
  cc.seed = LayerSeed(3, 2);
  const EnhancedTerrain enh(ce, dem, cfg.enhanced);
  const CraterField cr(cc, cfg.crater);
  const int level = 9;
  const double st = LevelStep(PyramidConfig{}, level);
  const auto r0 = static_cast<std::int64_t>(std::ceil((19.0 * kDegToRad + kPi / 2) / st));
  const auto c0 = static_cast<std::int64_t>(std::ceil((-33.2 * kDegToRad + kPi) / st));
  const PatchKey k{level, r0, c0, 32, 32};
  const Patch p = comp.Generate(k), pe = enh.Generate(k), pc = cr.Generate(k);
  for (std::size_t i = 0; i < p.height.size(); ++i) ASSERT_NEAR(p.height[i], pe.height[i] + pc.height[i], 1e-3);
  // The DEM as a reference surface: its bilinear height, NaN where it has none.
  const SourceReference ref(dem);
  EXPECT_NEAR(ref.Height(19.05 * kDegToRad, -33.05 * kDegToRad), Plane(19.05, -33.05), 2e-4);
  EXPECT_TRUE(std::isnan(ref.Height(19.195 * kDegToRad, -33.295 * kDegToRad)));
  EXPECT_TRUE(std::isnan(ref.Height(0.0, 0.0)));
  // Outside the DEM a patch holds NaN.
  const Patch far = dem->Generate(PatchKey{2, 10, 10, 4, 4});
  for (float v : far.height) EXPECT_TRUE(std::isnan(v));
  fs::remove_all(dir);
}

TEST(GdalDemOffNominal, MissingFileIsAClearError) {
  const std::string m = ErrorOf("/nonexistent/dir/mola.tif");
  EXPECT_NE(m.find("/nonexistent/dir/mola.tif"), std::string::npos) << m;
  EXPECT_NE(m.find("no such file"), std::string::npos) << m;
}

TEST(GdalDemOffNominal, CorruptFileIsAClearError) {
  const fs::path dir = TempDir();
  const std::string garbage = (dir / "garbage.tif").string();
  {
    std::ofstream f(garbage, std::ios::binary);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>((i * 7919) & 0xFF));
  }
  std::string m = ErrorOf(garbage);
  EXPECT_NE(m.find(garbage), std::string::npos) << m;
  // A TIFF header followed by garbage.
  const std::string badtiff = (dir / "badtiff.tif").string();
  {
    std::ofstream f(badtiff, std::ios::binary);
    f.write("II*\0", 4);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>((i * 31) & 0xFF));
  }
  m = ErrorOf(badtiff);
  EXPECT_NE(m.find(badtiff), std::string::npos) << m;
  const std::string empty = (dir / "empty.tif").string();
  { std::ofstream f(empty); }
  m = ErrorOf(empty);
  EXPECT_NE(m.find(empty), std::string::npos) << m;
  // Directory instead of a file.
  m = ErrorOf(dir.string());
  EXPECT_NE(m.find("no such file"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(GdalDemOffNominal, TruncatedFileIsAClearError) {
  const fs::path dir = TempDir();
  // Big enough that the data, not just the header, is cut.
  GeoTiffGrid g;
  g.rows = 200;
  g.cols = 300;
  g.west_deg = 0;
  g.north_deg = 10;
  g.cell_deg = 0.01;
  g.values.assign(g.rows * g.cols, 1.5f);
  const std::string full = (dir / "full.tif").string();
  WriteGeoTiff(full, g);
  const auto size = fs::file_size(full);
  for (double frac : {0.9, 0.5, 0.1, 0.01}) {
    const std::string cut = (dir / ("cut" + std::to_string(frac) + ".tif")).string();
    fs::copy_file(full, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, static_cast<std::uintmax_t>(static_cast<double>(size) * frac));
    const std::string m = ErrorOf(cut);
    std::printf("truncated to %.0f%%: %s\n", 100 * frac, m.c_str());
    EXPECT_NE(m.find(cut), std::string::npos) << frac << ": '" << m << "'";
  }
  fs::remove_all(dir);
}

TEST(GdalDemOffNominal, RotatedOrUngeoreferencedRasterRejected) {
  const fs::path dir = TempDir();
  GDALAllRegister();
  const std::string path = (dir / "rot.tif").string();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), 4, 4, 1, GDT_Float32, nullptr);
  double gt[6] = {0.0, 0.1, 0.01, 0.0, 0.01, -0.1};
  GDALSetGeoTransform(ds, gt);
  GDALClose(ds);
  EXPECT_NE(ErrorOf(path).find("rotated"), std::string::npos) << ErrorOf(path);
  const std::string nogeo = (dir / "nogeo.tif").string();
  ds = GDALCreate(GDALGetDriverByName("GTiff"), nogeo.c_str(), 4, 4, 1, GDT_Float32, nullptr);
  GDALClose(ds);
  EXPECT_NE(ErrorOf(nogeo).find("geotransform"), std::string::npos) << ErrorOf(nogeo);
  EXPECT_THROW(WriteGeoTiff((dir / "x.tif").string(), GeoTiffGrid{}), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace edl::terrain
