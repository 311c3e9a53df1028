// Unit tests for edl_planet against published values and closed forms:
// - WGS-84 defining constants and normal gravity: NIMA TR8350.2, 3rd ed.
//   (b = 6356752.3142 m; gamma_e = 9.7803253359, gamma_p = 9.8321849378 m/s^2).
// - Geodetic to geocentric worked example: EPSG Guidance Note 7-2 (IOGP 373-7-2),
//   sec. 4.1.1: 53d48'33.820"N, 2d07'46.380"E, h = 73.0 m on WGS 84 is
//   X = 3771793.968, Y = 140253.342, Z = 5124304.349 m.
// - Mars: NSSDC Mars Fact Sheet (as in /work/shared/reference/mars-and-pathfinder.md).
// - Zonal gravity closed forms on the axis and in the equatorial plane, derived
//   by hand from U = gm/r [1 - J2 (R/r)^2 P2 - J3 (R/r)^3 P3] (Vallado sec. 8.6.1).
#include "edl/planet.hpp"

#include <gtest/gtest.h>

#include "edl/test_util.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace edl {
namespace {

double Dms(double d, double m, double s) { return (d + m / 60.0 + s / 3600.0) * kDegToRad; }

using test::InvalidArgumentMessage;

TEST(GeodeticNominal, Wgs84EpsgWorkedExample) {
  const PlanetShape wgs = EarthWgs84Preset().shape;
  const double lat = Dms(53, 48, 33.820), lon = Dms(2, 7, 46.380);
  const Vec3 p = FromGeodetic(wgs, lat, lon, 73.0);
  EXPECT_NEAR(p.x(), 3771793.968, 1e-3);
  EXPECT_NEAR(p.y(), 140253.342, 1e-3);
  EXPECT_NEAR(p.z(), 5124304.349, 1e-3);
  const Geodetic g = ToGeodetic(wgs, Vec3(3771793.968, 140253.342, 5124304.349));
  // 1 mm on the ground is 1.6e-10 rad.
  EXPECT_NEAR(g.lat, lat, 3e-10);
  EXPECT_NEAR(g.lon, lon, 3e-10);
  EXPECT_NEAR(g.alt, 73.0, 2e-3);
}

TEST(GeodeticNominal, Wgs84PolesEquatorAndCentre) {
  const PlanetShape wgs = EarthWgs84Preset().shape;
  EXPECT_NEAR(wgs.PolarRadius(), 6356752.3142, 1e-4);  // TR8350.2 Table 3.3
  const Geodetic n = ToGeodetic(wgs, Vec3(0, 0, 6356752.3142 + 1000.0));
  EXPECT_DOUBLE_EQ(n.lat, kPi / 2.0);
  EXPECT_EQ(n.lon, 0.0);
  EXPECT_NEAR(n.alt, 1000.0, 1e-4);
  const Geodetic s = ToGeodetic(wgs, Vec3(0, 0, -6356752.3142));
  EXPECT_DOUBLE_EQ(s.lat, -kPi / 2.0);
  EXPECT_NEAR(s.alt, 0.0, 1e-4);
  const Geodetic e = ToGeodetic(wgs, Vec3(0, -6378137.0 - 5.0, 0));
  EXPECT_EQ(e.lat, 0.0);
  EXPECT_DOUBLE_EQ(e.lon, -kPi / 2.0);
  EXPECT_NEAR(e.alt, 5.0, 1e-9);
  // The centre: nearest surface points are the poles.
  const Geodetic c = ToGeodetic(wgs, Vec3::Zero());
  EXPECT_DOUBLE_EQ(c.lat, kPi / 2.0);
  EXPECT_NEAR(c.alt, -wgs.PolarRadius(), 1e-6);
}

// The round trip position -> geodetic -> position is exact to round-off: at
// most 4 units in the last place of max(|p|, a) (one ulp is 0.93 nm at the Earth's
// radius, 0.47 nm at Mars'), so a flat 1e-9 m bound is not reachable in double
// precision at the Earth's radius; the height is recovered to 2 nm.
TEST(GeodeticNominal, RoundTripToRoundOffEverywhere) {
  for (const PlanetShape& shape : {EarthWgs84Preset().shape, MarsPreset().shape, PlanetShape{3389.5e3, 0.0}}) {
    double worst_ulps = 0.0;
    for (double lat_deg = -90.0; lat_deg <= 90.0; lat_deg += 7.5) {
      for (double lon_deg = -180.0; lon_deg < 180.0; lon_deg += 45.0) {
        for (double alt : {-3000.0e3, -20.0e3, -1.0, 0.0, 1.0, 130.0e3, 20000.0e3}) {
          const Vec3 p = FromGeodetic(shape, lat_deg * kDegToRad, lon_deg * kDegToRad, alt);
          const Vec3 back = FromGeodetic(shape, ToGeodetic(shape, p));
          const double scale = std::max(p.norm(), shape.equatorial_radius);
          const double ulp = std::nextafter(scale, 1e300) - scale;
          worst_ulps = std::max(worst_ulps, (back - p).norm() / ulp);
          if (alt > -20.0e3 && alt <= 130.0e3 && std::abs(lat_deg) < 90.0) {
            const Geodetic g = ToGeodetic(shape, p);
            EXPECT_NEAR(g.lat, lat_deg * kDegToRad, 1e-13);
            EXPECT_NEAR(g.alt, alt, 2e-9);
          }
        }
      }
    }
    EXPECT_LE(worst_ulps, 4.0) << "a = " << shape.equatorial_radius;
  }
}

TEST(GeodeticNominal, DeepInteriorIncludingInsideTheEvolute) {
  const PlanetShape wgs = EarthWgs84Preset().shape;
  // Points within a e^2 (~42.7 km) of the centre, on and off the equator.
  for (const Vec3& p : {Vec3(10.0e3, 0, 0), Vec3(0, 30.0e3, 0), Vec3(10.0e3, 0, 1.0), Vec3(1.0, 2.0, 3.0)}) {
    const Geodetic g = ToGeodetic(wgs, p);
    ASSERT_TRUE(std::isfinite(g.lat) && std::isfinite(g.alt));
    EXPECT_LT((FromGeodetic(wgs, g) - p).norm(), 1e-8) << p.transpose();
    // Depth is at most the polar radius (the closest surface point).
    EXPECT_GE(g.alt, -wgs.PolarRadius() - 1e-6);
    EXPECT_LT(g.alt, -wgs.PolarRadius() + p.norm() + 1e-6);
  }
}

TEST(GeodeticNominal, LocalNedDownIsTheInwardNormal) {
  const PlanetShape mars = MarsPreset().shape;
  const double lat = 22.6303 * kDegToRad, lon = 338.1691 * kDegToRad;
  const Vec3 p = FromGeodetic(mars, lat, lon, 5000.0);
  const Mat3 R = RotationPLGeodetic(mars, p);
  // Moving along "down" by 100 m lowers the height by 100 m and keeps lat/lon.
  const Geodetic g = ToGeodetic(mars, p + 100.0 * R.col(2));
  EXPECT_NEAR(g.alt, 4900.0, 1e-7);
  EXPECT_NEAR(g.lat, lat, 1e-13);
  EXPECT_NEAR(std::remainder(g.lon - lon, 2.0 * kPi), 0.0, 1e-13);
  EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0.0, 1e-15);
}

TEST(GravityNominal, PointMassInverseSquare) {
  GravityConfig g = MarsPreset().gravity;
  g.model = GravityModel::kPointMass;
  const Vec3 p(1.0e6, -2.0e6, 2.5e6);
  const Vec3 a = GravityAcceleration(g, p);
  EXPECT_NEAR(a.norm(), 4.282837e13 / p.squaredNorm(), 1e-15);
  EXPECT_NEAR(a.normalized().dot(-p.normalized()), 1.0, 1e-15);
}

TEST(GravityNominal, ZonalTermsOnAxisAndEquator) {
  const PlanetPreset m = MarsPreset();
  GravityConfig g = m.gravity;
  const double R = g.reference_radius, mu = g.gm, r = R + 100.0e3, rr = R / r;
  g.model = GravityModel::kJ2;
  // Equator: |a| = mu/r^2 (1 + 3/2 J2 (R/r)^2), radial. Pole: mu/r^2 (1 - 3 J2 (R/r)^2).
  const Vec3 ae = GravityAcceleration(g, Vec3(r, 0, 0));
  EXPECT_NEAR(ae.x(), -mu / (r * r) * (1.0 + 1.5 * g.j2 * rr * rr), 1e-14);
  EXPECT_EQ(ae.z(), 0.0);
  const Vec3 ap = GravityAcceleration(g, Vec3(0, 0, r));
  EXPECT_NEAR(ap.z(), -mu / (r * r) * (1.0 - 3.0 * g.j2 * rr * rr), 1e-14);
  // J3 in the equatorial plane: a_z = +3/2 J3 mu R^3 / r^5 (towards +z for J3 > 0).
  g.model = GravityModel::kJ3;
  const Vec3 ae3 = GravityAcceleration(g, Vec3(0, r, 0));
  EXPECT_NEAR(ae3.z(), 1.5 * g.j3 * mu * R * R * R / std::pow(r, 5), 1e-15);
  // On the axis: P3(1) = 1, a_z = -mu/r^2 (1 - 3 J2 (R/r)^2 - 4 J3 (R/r)^3).
  const Vec3 ap3 = GravityAcceleration(g, Vec3(0, 0, r));
  EXPECT_NEAR(ap3.z(), -mu / (r * r) * (1.0 - 3.0 * g.j2 * rr * rr - 4.0 * g.j3 * rr * rr * rr), 1e-14);
}

TEST(GravityNominal, AccelerationIsTheGradientOfThePotential) {
  const GravityConfig g = EarthWgs84Preset().gravity;  // J3 model
  const Vec3 p(3.0e6, 4.0e6, 4.5e6);
  const double h = 1.0;
  Vec3 grad;
  for (int i = 0; i < 3; ++i) {
    Vec3 d = Vec3::Zero();
    d(i) = h;
    grad(i) = (GravityPotential(g, p + d) - GravityPotential(g, p - d)) / (2.0 * h);
  }
  EXPECT_LT((grad - GravityAcceleration(g, p)).norm(), 1e-8 * grad.norm());
}

TEST(GravityNominal, Wgs84NormalGravityAtEquatorAndPole) {
  // Published normal gravity includes the centrifugal term and all zonal
  // terms of the normal field; J2 alone reproduces it to ~4e-5 (the
  // omitted J4 ~ -2.4e-6 and higher terms).
  const PlanetPreset e = EarthWgs84Preset();
  GravityConfig g = e.gravity;
  g.model = GravityModel::kJ2;
  const double w = e.rotation_rate, a = e.shape.equatorial_radius, b = e.shape.PolarRadius();
  const double ge = GravityAcceleration(g, Vec3(a, 0, 0)).norm() - w * w * a;
  const double gp = GravityAcceleration(g, Vec3(0, 0, b)).norm();
  EXPECT_NEAR(ge, 9.7803253359, 5e-5 * 9.78);
  EXPECT_NEAR(gp, 9.8321849378, 5e-5 * 9.83);
}

TEST(PlanetPresetNominal, MarsAndEarthConstants) {
  const PlanetPreset m = MarsPreset();
  EXPECT_EQ(m.gravity.gm, 4.282837e13);
  EXPECT_NEAR(m.shape.PolarRadius(), 3376.2e3, 1e-6);
  EXPECT_EQ(m.gravity.j2, 1960.45e-6);
  EXPECT_EQ(m.gravity.j3, 31.5e-6);
  EXPECT_EQ(m.rotation_rate, 7.088218e-5);
  const PlanetPreset e = EarthWgs84Preset();
  EXPECT_EQ(e.shape.equatorial_radius, 6378137.0);
  EXPECT_EQ(1.0 / e.shape.flattening, 298.257223563);
  EXPECT_EQ(e.gravity.gm, 3.986004418e14);
  EXPECT_EQ(e.gravity.j2, 1.08262982e-3);
  EXPECT_EQ(e.gravity.j3, -2.5324e-6);
  EXPECT_EQ(e.rotation_rate, 7.292115e-5);
  EXPECT_NO_THROW(Validate(m.shape));
  EXPECT_NO_THROW(Validate(e.gravity));
}

TEST(PlanetOffNominal, InvalidShapeAndGravityThrowNamingTheField) {
  EXPECT_NE(InvalidArgumentMessage([] { Validate(PlanetShape{-1.0, 0.0}, "p"); }).find("p.equatorial_radius"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { Validate(PlanetShape{1.0, 1.0}, "p"); }).find("p.flattening"),
            std::string::npos);
  GravityConfig g;
  g.gm = -1.0;
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(g, "grav"); }).find("grav.gm"), std::string::npos);
  g = GravityConfig{};
  g.reference_radius = 0.0;
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(g, "grav"); }).find("reference_radius"), std::string::npos);
  g = GravityConfig{};
  g.j2 = std::nan("");
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(g, "grav"); }).find("j2"), std::string::npos);
  g = GravityConfig{};
  g.model = static_cast<GravityModel>(7);
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(g, "grav"); }).find("model"), std::string::npos);
}

}  // namespace
}  // namespace edl
