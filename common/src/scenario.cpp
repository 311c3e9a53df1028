#include "edl/scenario.hpp"

#include "edl/planet.hpp"

#include <set>

namespace edl {

PlanetParams ParsePlanet(const config::Node& root) {
  PlanetParams p;
  const auto node = root.OptionalChild("planet");
  if (!node) return p;  // Mars by default
  const std::string preset = node->OneOf("preset", {"mars", "earth"}, "mars");
  if (preset == "earth") {
    // WGS-84 (NIMA TR8350.2, 3rd ed., 2000): a, f, GM, rotation; J2 = -C20
    // sqrt(5) of EGM96 as in NASA/TM-2015-218675 Table 73; J3 of EGM96.
    // Sphere: the radius of equal surface area (Table 73).
    p.name = "earth";
    p.gm = 3.986004418e14;
    p.shape = PlanetParams::Shape::kEllipsoid;
    p.equatorial_radius = 6378137.0;
    p.polar_radius = 6378137.0 * (1.0 - 1.0 / 298.257223563);
    p.reference_radius = 6371007.1809;
    p.rotation_rate = 7.292115e-5;
    p.j2 = 1.08262982e-3;
    p.j3 = -2.5324e-6;
  }
  const std::string shape = node->OneOf("shape", {"sphere", "ellipsoid"},
                                        p.shape == PlanetParams::Shape::kSphere ? "sphere" : "ellipsoid");
  p.shape = shape == "sphere" ? PlanetParams::Shape::kSphere : PlanetParams::Shape::kEllipsoid;
  p.reference_radius = node->Number("sphere_radius_m", p.reference_radius, config::kPositive);
  const std::string gravity = node->OneOf("gravity", {"point_mass", "j2", "j3"}, "j2");
  p.gravity = gravity == "point_mass" ? PlanetParams::Gravity::kPointMass
              : gravity == "j2"       ? PlanetParams::Gravity::kJ2
                                      : PlanetParams::Gravity::kJ3;
  p.gm = node->Number("gm_m3ps2", p.gm, config::kPositive);
  p.rotation_rate = node->Number("rotation_rate_radps", p.rotation_rate, {-1.0, 1.0});
  node->Finish();
  return p;
}

TimeParams ParseTime(const config::Node& root) {
  TimeParams t;
  const auto node = root.Child("time");
  const double dt = node.Number("dt_s", {kMinStepS, kMaxStepS});
  t.dt = StepFromSeconds(dt);
  t.max_time = FromSeconds(node.Number("max_time_s", {0.0, 1e7, true, false}));
  node.Finish();
  return t;
}

void RequireFileSafeName(const config::Node& node, const std::string& key, const std::string& value) {
  if (value.empty()) node.FailKey(key, "must not be empty");
  if (value.size() > 64) {
    node.FailKey(key, "is " + std::to_string(value.size()) + " characters long; at most 64 (it becomes part of file names)");
  }
  if (value.front() == '.') node.FailKey(key, "'" + value + "' must not start with '.' (it becomes part of file names)");
  for (char c : value) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) {
      node.FailKey(key, "'" + value + "' may hold only letters, digits, '_', '-' and '.' (it becomes part of file names)");
    }
  }
}

std::vector<BodyInfo> ListBodies(const config::Node& root) {
  std::vector<BodyInfo> out;
  std::set<std::string> names;
  std::uint32_t id = 1;
  for (const config::Node& b : root.Child("vehicle").Sequence("bodies")) {
    const std::string name = b.String("name");
    RequireFileSafeName(b, "name", name);
    if (!names.insert(name).second) b.FailKey("name", "duplicate body name '" + name + "'");
    out.push_back({id++, name});
  }
  if (out.empty()) root.Child("vehicle").FailKey("bodies", "at least one body is required");
  return out;
}

PlanetShape ShapeOf(const PlanetParams& planet) {
  PlanetShape s;
  s.equatorial_radius = planet.SurfaceRadius();
  s.flattening = planet.Flattening();
  return s;
}

GravityConfig GravityOf(const PlanetParams& planet) {
  GravityConfig g;
  g.gm = planet.gm;
  g.reference_radius = planet.equatorial_radius;
  g.j2 = planet.j2;
  g.j3 = planet.j3;
  g.model = planet.gravity == PlanetParams::Gravity::kPointMass ? GravityModel::kPointMass
            : planet.gravity == PlanetParams::Gravity::kJ2      ? GravityModel::kJ2
                                                                : GravityModel::kJ3;
  return g;
}

Kinematics ComputeKinematics(const Vec3& p_N, const Vec3& v_N, double t, const PlanetParams& planet) {
  Kinematics k;
  const Mat3 R_NP = RotationNP(planet.rotation_rate * t);
  const Mat3 R_PN = R_NP.transpose();
  const Vec3 w_N(0.0, 0.0, planet.rotation_rate);
  k.p_P = R_PN * p_N;
  k.v_P = R_PN * (v_N - w_N.cross(p_N));
  if (planet.shape == PlanetParams::Shape::kSphere) {
    const Spherical s = ToSpherical(k.p_P);
    k.lat = s.lat;
    k.lon = s.lon;
    k.alt = s.radius - planet.reference_radius;
  } else {
    const Geodetic g = ToGeodetic(ShapeOf(planet), k.p_P);
    k.lat = g.lat;
    k.lon = g.lon;
    k.alt = g.alt;
  }
  k.v_rel = k.v_P.norm();
  k.v_L = RotationPL(k.lat, k.lon).transpose() * k.v_P;
  const PathAngles a = ToPathAngles(k.v_L);
  k.fpa = a.fpa;
  k.azimuth = a.azimuth;
  return k;
}

Publish ParsePublish(const config::Node& scenario) {
  const auto run = scenario.OptionalChild("run");
  if (!run) return Publish::kAll;
  const std::string p = run->OneOf("publish", {"all", "states", "none"}, "all");
  return p == "none" ? Publish::kNone : p == "states" ? Publish::kStates : Publish::kAll;
}

}  // namespace edl
