#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "edl/terrain/esri_ascii_dem.hpp"
#include "edl/terrain/plane_terrain.hpp"
#include "edl/terrain/sphere_terrain.hpp"
#include "edl/terrain/terrain_stack.hpp"

namespace edl::terrain {
namespace {

constexpr double kR = 3389500.0;  // [m] reference radius used throughout

TerrainQuery Deg(double lat_deg, double lon_deg) { return {lat_deg * kDegToRad, lon_deg * kDegToRad}; }

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::path(::testing::TempDir()) /
          (std::string("edl_terrain_") + info->test_suite_name() + "_" + info->name() + "_" + name))
      .string();
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return path;
}

// Expects a runtime_error whose message names the file and, if line > 0, "path:line:".
void ExpectFileError(const std::string& path, int line, const std::string& fragment) {
  try {
    EsriAsciiDem dem(EsriAsciiDemConfig{path, kR});
    ADD_FAILURE() << "no exception for " << path;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    const std::string where = line > 0 ? path + ":" + std::to_string(line) + ":" : path;
    EXPECT_NE(msg.find(where), std::string::npos) << "message: " << msg << "\nexpected: " << where;
    EXPECT_NE(msg.find(fragment), std::string::npos) << "message: " << msg << "\nexpected: " << fragment;
  }
}

// ---------------------------------------------------------------- sphere

TEST(SphereTerrain, Nominal_ConstantHeightRadialNormal) {
  const SphereTerrain s(SphereTerrainConfig{-1234.5});
  for (const auto& q : {Deg(0, 0), Deg(45, 90), Deg(-89, -170), Deg(90, 0)}) {
    const TerrainAnswer a = s.Query(q);
    ASSERT_TRUE(a.valid);
    EXPECT_DOUBLE_EQ(a.height, -1234.5);
    EXPECT_LT((a.normal_P - FromSpherical(q.lat, q.lon, 1.0)).norm(), 1e-15);
  }
  EXPECT_NE(s.Describe().find("SphereTerrain"), std::string::npos);
}

TEST(SphereTerrain, OffNominal_NonFiniteQueryInvalidAndBadConfigThrows) {
  const SphereTerrain s(SphereTerrainConfig{});
  EXPECT_FALSE(s.Query({std::nan(""), 0.0}).valid);
  EXPECT_FALSE(s.Query({0.0, std::numeric_limits<double>::infinity()}).valid);
  EXPECT_THROW(SphereTerrain(SphereTerrainConfig{std::nan("")}), std::invalid_argument);
}

// ---------------------------------------------------------------- plane

PlaneTerrainConfig Site() { return PlaneTerrainConfig{kR, 20.0 * kDegToRad, 40.0 * kDegToRad, 1000.0}; }

TEST(PlaneTerrain, Nominal_AtSiteEqualsHeightNormalIsSiteRadial) {
  const PlaneTerrain p(Site());
  const TerrainAnswer a = p.Query(Deg(20, 40));
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.height, 1000.0, 1e-6);
  EXPECT_LT((a.normal_P - FromSpherical(20 * kDegToRad, 40 * kDegToRad, 1.0)).norm(), 1e-15);
}

TEST(PlaneTerrain, Nominal_GrowsAsOneOverCosOffSite) {
  const PlaneTerrain p(Site());
  // 30 deg north of the site along its meridian:
  // (3389500 + 1000) / cos(30 deg) - 3389500 = 3390500 * 2 / sqrt(3) - 3389500.
  const TerrainAnswer a30 = p.Query(Deg(50, 40));
  ASSERT_TRUE(a30.valid);
  EXPECT_NEAR(a30.height, 525512.175374852, 1e-6);
  // 10 deg south: 3390500 / cos(10 deg) - 3389500.
  const TerrainAnswer a10 = p.Query(Deg(10, 40));
  ASSERT_TRUE(a10.valid);
  EXPECT_NEAR(a10.height, 53303.92759861844, 1e-6);
  // The normal stays the site radial everywhere.
  EXPECT_LT((a30.normal_P - FromSpherical(20 * kDegToRad, 40 * kDegToRad, 1.0)).norm(), 1e-15);
  // Symmetric: 30 deg south equals 30 deg north.
  EXPECT_NEAR(p.Query(Deg(-10, 40)).height, a30.height, 1e-6);
}

TEST(PlaneTerrain, OffNominal_InvalidBeyondSixtyDegrees) {
  const PlaneTerrain p(Site());
  EXPECT_TRUE(p.Query(Deg(20 + 59.9, 40)).valid);
  EXPECT_FALSE(p.Query(Deg(20 + 60.1, 40)).valid);
  EXPECT_FALSE(p.Query(Deg(-20, 40 + 180)).valid);  // antipode
  EXPECT_FALSE(p.Query({std::nan(""), 0.0}).valid);
}

TEST(PlaneTerrain, OffNominal_BadConfigThrowsNamingField) {
  auto expect_field = [](PlaneTerrainConfig c, const std::string& field) {
    try {
      PlaneTerrain p(c);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto c = Site();
  c.reference_radius = 0.0;
  expect_field(c, "reference_radius");
  c = Site();
  c.site_lat = 2.0;
  expect_field(c, "site_lat");
  c = Site();
  c.site_lon = std::numeric_limits<double>::infinity();
  expect_field(c, "site_lon");
  c = Site();
  c.height = -kR;
  expect_field(c, "height");
}

// ---------------------------------------------------------------- DEM

// Tilted plane z = a * lon_deg + b * lat_deg + c. With these a, b the slopes at
// the equator are dz/dE = a * (180/pi) / R = 0.1 and dz/dN = b * (180/pi) / R = 0.2.
constexpr double kA = 0.1 * kR * kDegToRad;  // [m/deg]
constexpr double kB = 0.2 * kR * kDegToRad;  // [m/deg]
constexpr double kC = -2000.0;               // [m]
double PlaneZ(double lat_deg, double lon_deg) { return kA * lon_deg + kB * lat_deg + kC; }

// 9 x 9 cell centres at -1, -0.75, ..., 1 deg in both lat and lon.
EsriGrid PlaneGrid() {
  EsriGrid g;
  g.ncols = 9;
  g.nrows = 9;
  g.xllcorner = -1.125;
  g.yllcorner = -1.125;
  g.cellsize = 0.25;
  for (std::size_t r = 0; r < g.nrows; ++r) {
    const double lat = 1.0 - 0.25 * static_cast<double>(r);  // row 0 = north
    for (std::size_t c = 0; c < g.ncols; ++c) g.values.push_back(PlaneZ(lat, -1.0 + 0.25 * static_cast<double>(c)));
  }
  return g;
}

std::string WritePlaneDem() {
  const std::string path = TempPath("plane.asc");
  EsriAsciiDem::WriteEsriAsciiDem(path, PlaneGrid());
  return path;
}

TEST(EsriAsciiDem, Nominal_BilinearReproducesPlaneOnNodes) {
  const EsriAsciiDem dem(EsriAsciiDemConfig{WritePlaneDem(), kR});
  EXPECT_EQ(dem.grid().ncols, 9u);
  EXPECT_EQ(dem.grid().nrows, 9u);
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 8; ++j) {
      const double lat = -1.0 + 0.25 * i, lon = -1.0 + 0.25 * j;
      const TerrainAnswer a = dem.Query(Deg(lat, lon));
      ASSERT_TRUE(a.valid) << lat << " " << lon;
      EXPECT_NEAR(a.height, PlaneZ(lat, lon), 1e-6) << lat << " " << lon;
    }
  }
}

TEST(EsriAsciiDem, Nominal_BilinearReproducesPlaneBetweenNodes) {
  const EsriAsciiDem dem(EsriAsciiDemConfig{WritePlaneDem(), kR});
  for (const auto& [lat, lon] : {std::pair{0.1, 0.2}, {-0.93, 0.61}, {0.999, -0.999}, {0.37, -0.12}}) {
    const TerrainAnswer a = dem.Query(Deg(lat, lon));
    ASSERT_TRUE(a.valid);
    EXPECT_NEAR(a.height, PlaneZ(lat, lon), 1e-6) << lat << " " << lon;
  }
}

TEST(EsriAsciiDem, Nominal_NormalOfTiltedPlaneMatchesHandComputed) {
  const EsriAsciiDem dem(EsriAsciiDemConfig{WritePlaneDem(), kR});
  // At (0, 0): up = +x, east = +y, north = +z in P; slopes dz/dE = 0.1,
  // dz/dN = 0.2, so n = (1, -0.1, -0.2) / sqrt(1.05).
  const TerrainAnswer a = dem.Query(Deg(0.1, 0.0) /* between nodes */);
  const TerrainAnswer a0 = dem.Query({0.0, 0.0});
  ASSERT_TRUE(a0.valid);
  const Vec3 expected = Vec3(1.0, -0.1, -0.2) / std::sqrt(1.05);
  EXPECT_LT((a0.normal_P - expected).norm(), 1e-12) << a0.normal_P.transpose();
  EXPECT_NEAR(a0.normal_P.norm(), 1.0, 1e-15);
  // Off the equator the east slope grows as 1 / cos(lat).
  ASSERT_TRUE(a.valid);
  const double lat = 0.1 * kDegToRad;
  const Vec3 up = FromSpherical(lat, 0.0, 1.0), north(-std::sin(lat), 0.0, std::cos(lat)), east(0, 1, 0);
  const Vec3 expected_a = (up - 0.2 * north - 0.1 / std::cos(lat) * east).normalized();
  EXPECT_LT((a.normal_P - expected_a).norm(), 1e-12);
}

TEST(EsriAsciiDem, Nominal_CenterRegistrationCaseInsensitiveAndLongitudeWrap) {
  // Centre-registered, mixed-case keys, CRLF: centres at lon 350, 355, 360 deg, lat 10, 15 deg.
  const std::string path = WriteText("center.asc",
                                     "NCOLS 3\nNRows 2\nXLLCENTER 350\nyllCenter 10\nCellSize 5\n"
                                     "\r\n"
                                     "20 30 40\r\n"
                                     "0 10 20\r\n");
  const EsriAsciiDem dem(EsriAsciiDemConfig{path, kR});
  EXPECT_DOUBLE_EQ(dem.grid().xllcorner, 347.5);
  EXPECT_DOUBLE_EQ(dem.grid().yllcorner, 7.5);
  EXPECT_FALSE(dem.grid().nodata_value.has_value());
  EXPECT_NEAR(dem.Query(Deg(10, 350)).height, 0.0, 1e-9);
  EXPECT_NEAR(dem.Query(Deg(15, 360)).height, 40.0, 1e-9);
  // Query at lon -7.5 deg is lon 352.5 in the grid: midway in both axes.
  EXPECT_NEAR(dem.Query(Deg(12.5, -7.5)).height, 15.0, 1e-9);
  EXPECT_NE(dem.Describe().find(path), std::string::npos);
}

TEST(EsriAsciiDem, OffNominal_OutsideGridInvalid) {
  const EsriAsciiDem dem(EsriAsciiDemConfig{WritePlaneDem(), kR});
  EXPECT_FALSE(dem.Query(Deg(1.01, 0.0)).valid);
  EXPECT_FALSE(dem.Query(Deg(0.0, -1.01)).valid);
  EXPECT_FALSE(dem.Query(Deg(45.0, 120.0)).valid);
  EXPECT_FALSE(dem.Query({std::nan(""), 0.0}).valid);
}

TEST(EsriAsciiDem, OffNominal_NodataCornerMakesItsCellsInvalid) {
  // 4 x 3 nodes; the north-west node is NODATA.
  const std::string path = WriteText("nodata.asc",
                                     "ncols 4\nnrows 3\nxllcorner -0.5\nyllcorner -0.5\ncellsize 1\n"
                                     "NODATA_value -9999\n"
                                     "-9999 1 2 3\n"
                                     "0 1 2 3\n"
                                     "0 1 2 3\n");
  const EsriAsciiDem dem(EsriAsciiDemConfig{path, kR});
  ASSERT_TRUE(dem.grid().nodata_value.has_value());
  EXPECT_EQ(*dem.grid().nodata_value, -9999.0);
  // Centres: lon 0..3, lat 0..2; NODATA at (lat 2, lon 0).
  EXPECT_FALSE(dem.Query(Deg(1.5, 0.5)).valid);  // cell touching NODATA
  EXPECT_FALSE(dem.Query(Deg(2.0, 0.0)).valid);  // on the NODATA node
  const TerrainAnswer ok = dem.Query(Deg(1.5, 1.5));
  ASSERT_TRUE(ok.valid);
  EXPECT_NEAR(ok.height, 1.5, 1e-9);
  EXPECT_TRUE(dem.Query(Deg(0.5, 0.5)).valid);
}

TEST(EsriAsciiDem, OffNominal_MissingFile) {
  const std::string path = TempPath("does_not_exist.asc");
  ExpectFileError(path, 0, "cannot open");
}

const std::string kGoodHeader = "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n";  // lines 1-5

TEST(EsriAsciiDem, OffNominal_UnknownHeaderKey) {
  ExpectFileError(WriteText("a.asc", "ncols 3\nnrows 3\nfoo 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n1 2 3\n1 2 3\n"),
                  3, "unknown header key 'foo'");
}

TEST(EsriAsciiDem, OffNominal_MissingHeaderKey) {
  // No cellsize: detected where the data starts, line 5.
  ExpectFileError(WriteText("a.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\n1 2 3\n1 2 3\n1 2 3\n"), 5,
                  "missing header key 'cellsize'");
  ExpectFileError(WriteText("b.asc", ""), 1, "missing header key 'ncols'");
}

TEST(EsriAsciiDem, OffNominal_RepeatedOrValuelessHeaderKey) {
  ExpectFileError(WriteText("a.asc", "ncols 3\nnrows 3\nxllcorner 0\nxllcenter 0\n"), 4, "repeated");
  ExpectFileError(WriteText("b.asc", "ncols 3\nnrows\n"), 2, "exactly one value");
}

TEST(EsriAsciiDem, OffNominal_NonNumericHeaderValue) {
  ExpectFileError(WriteText("a.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize abc\n"), 5,
                  "non-numeric value 'abc'");
  ExpectFileError(WriteText("b.asc", "ncols 3\nnrows 2.5\n"), 2, "positive integer");
  ExpectFileError(WriteText("c.asc", "ncols 3\nnrows 3\nxllcorner nan\n"), 3, "non-numeric");
}

TEST(EsriAsciiDem, OffNominal_NonNumericDataValue) {
  ExpectFileError(WriteText("a.asc", kGoodHeader + "1 2 3\n1 x 3\n1 2 3\n"), 7, "non-numeric value 'x'");
  ExpectFileError(WriteText("b.asc", kGoodHeader + "1 2 3\n1 2 3\n1 2 3e\n"), 8, "non-numeric value '3e'");
}

// Issue 19: a height of 1e300 loaded, and the run touched down at step 0.
TEST(EsriAsciiDem, OffNominal_AbsurdHeightNamesRowAndColumn) {
  ExpectFileError(WriteText("a.asc", kGoodHeader + "1 2 3\n1 2 1e300\n1 2 3\n"), 7,
                  "data row 2, column 3: height 1e300 m is more than 100 km from the reference radius");
  ExpectFileError(WriteText("b.asc", kGoodHeader + "-100001 2 3\n1 2 3\n1 2 3\n"), 6,
                  "data row 1, column 1: height -100001 m");
  // The bound itself and a declared NODATA_value beyond it are accepted.
  EXPECT_NO_THROW(EsriAsciiDem(EsriAsciiDemConfig{
      WriteText("c.asc", kGoodHeader + "100000 2 3\n1 -100000 3\n1 2 3\n"), kR}));
  EXPECT_NO_THROW(EsriAsciiDem(EsriAsciiDemConfig{
      WriteText("d.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -3.4e38\n"
                         "-3.4e38 2 3\n1 2 3\n1 2 3\n"),
      kR}));
}

TEST(EsriAsciiDem, OffNominal_WrongNumberOfValuesInRow) {
  ExpectFileError(WriteText("a.asc", kGoodHeader + "1 2 3\n1 2 3\n1 2\n"), 8, "has 2 values, expected ncols = 3");
  ExpectFileError(WriteText("b.asc", kGoodHeader + "1 2 3 4\n1 2 3\n1 2 3\n"), 6, "has 4 values");
}

TEST(EsriAsciiDem, OffNominal_TruncatedFile) {
  ExpectFileError(WriteText("a.asc", kGoodHeader + "1 2 3\n1 2 3\n"), 8, "truncated");
  ExpectFileError(WriteText("b.asc", kGoodHeader), 6, "truncated");
}

TEST(EsriAsciiDem, OffNominal_ExtraRows) {
  ExpectFileError(WriteText("a.asc", kGoodHeader + "1 2 3\n1 2 3\n1 2 3\n1 2 3\n"), 9, "extra data");
}

TEST(EsriAsciiDem, OffNominal_NonPositiveCellsize) {
  ExpectFileError(WriteText("a.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 0\n"), 5, "cellsize must be > 0");
  ExpectFileError(WriteText("b.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize -1\n"), 5, "cellsize must be > 0");
}

TEST(EsriAsciiDem, OffNominal_AbsurdSizes) {
  ExpectFileError(WriteText("a.asc", "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1e-6\n1\n"), 2,
                  "cap");
  ExpectFileError(WriteText("b.asc", "ncols 1000000000000\n"), 1, "absurdly large");
  ExpectFileError(WriteText("c.asc", "ncols 99999999999999999999999\n"), 1, "positive integer");
  ExpectFileError(WriteText("d.asc", "ncols -3\n"), 1, "positive integer");
  ExpectFileError(WriteText("e.asc", "ncols 1\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n"), 2, "2 x 2");
  // Latitudes off the planet.
  ExpectFileError(WriteText("f.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 89\ncellsize 1\n1 2 3\n"), 5,
                  "outside [-90, 90]");
}

TEST(EsriAsciiDem, OffNominal_BinaryGarbageThrowsCleanly) {
  const std::string garbage("\x7f" "ELF\x01\x02\x00\xff\xfe\n\x00\x00 1 2\n", 17);
  ExpectFileError(WriteText("a.asc", garbage), 1, "unknown header key");
}

TEST(EsriAsciiDem, OffNominal_BadReferenceRadiusThrows) {
  EXPECT_THROW(EsriAsciiDem(EsriAsciiDemConfig{WritePlaneDem(), 0.0}), std::invalid_argument);
  EsriGrid g = PlaneGrid();
  g.values.pop_back();
  EXPECT_THROW(EsriAsciiDem::WriteEsriAsciiDem(TempPath("x.asc"), g), std::invalid_argument);
}

// ---------------------------------------------------------------- stack

TEST(TerrainStack, Nominal_DemOverSphereFallback) {
  TerrainStack stack;
  stack.Add(std::make_shared<EsriAsciiDem>(EsriAsciiDemConfig{WritePlaneDem(), kR}));
  stack.Add(std::make_shared<SphereTerrain>(SphereTerrainConfig{-500.0}));
  ASSERT_EQ(stack.size(), 2u);

  const StackAnswer in = stack.QueryWithSource(Deg(0.5, 0.5));
  ASSERT_TRUE(in.answer.valid);
  EXPECT_EQ(in.source_index, 0);
  EXPECT_NEAR(in.answer.height, PlaneZ(0.5, 0.5), 1e-6);

  const StackAnswer out = stack.QueryWithSource(Deg(30.0, 100.0));
  ASSERT_TRUE(out.answer.valid);
  EXPECT_EQ(out.source_index, 1);
  EXPECT_DOUBLE_EQ(out.answer.height, -500.0);
  EXPECT_DOUBLE_EQ(stack.Query(Deg(30.0, 100.0)).height, -500.0);
  EXPECT_NE(stack.Describe().find("EsriAsciiDem"), std::string::npos);
}

TEST(TerrainStack, Nominal_OrderDecides) {
  TerrainStack stack;
  stack.Add(std::make_shared<SphereTerrain>(SphereTerrainConfig{-500.0}));
  stack.Add(std::make_shared<EsriAsciiDem>(EsriAsciiDemConfig{WritePlaneDem(), kR}));
  const StackAnswer in = stack.QueryWithSource(Deg(0.5, 0.5));
  EXPECT_EQ(in.source_index, 0);
  EXPECT_DOUBLE_EQ(in.answer.height, -500.0);
}

TEST(TerrainStack, OffNominal_EmptyOrAllInvalid) {
  TerrainStack stack;
  StackAnswer a = stack.QueryWithSource(Deg(0, 0));
  EXPECT_FALSE(a.answer.valid);
  EXPECT_EQ(a.source_index, -1);
  stack.Add(std::make_shared<PlaneTerrain>(Site()));
  a = stack.QueryWithSource(Deg(-20, 220));
  EXPECT_FALSE(a.answer.valid);
  EXPECT_EQ(a.source_index, -1);
  EXPECT_THROW(stack.Add(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace edl::terrain
