// Vectors, rotations and the frames every service shares.
// Frames (monogram notation, see docs/architecture.md):
//   N planet-centred inertial, P planet-fixed rotating (rotates about +z of N),
//   L local north-east-down at a point, B body.
// At t = 0 the P and N axes coincide; P has turned by w * t about z at time t.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace edl {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
inline constexpr double kStandardGravity = 9.80665;  // [m/s^2] g0, for g-loads

// Rotation of the planet-fixed frame P relative to N after turning angle theta
// about the common z axis: v_N = R_NP(theta) * v_P.
inline Mat3 RotationNP(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

// Spherical (areocentric) coordinates of a point in P: latitude, east
// longitude in [-pi, pi], radius.
struct Spherical {
  double lat{0.0};     // [rad]
  double lon{0.0};     // [rad]
  double radius{0.0};  // [m]
};

inline Spherical ToSpherical(const Vec3& p_P) {
  Spherical s;
  s.radius = p_P.norm();
  const double rxy = std::hypot(p_P.x(), p_P.y());
  s.lat = std::atan2(p_P.z(), rxy);
  s.lon = std::atan2(p_P.y(), p_P.x());
  return s;
}

inline Vec3 FromSpherical(double lat, double lon, double radius) {
  return radius * Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
}

// Rotation from local north-east-down (L) at (lat, lon) to P: v_P = R_PL * v_L.
// Columns are the north, east and down unit vectors in P.
inline Mat3 RotationPL(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat);
  const double so = std::sin(lon), co = std::cos(lon);
  Mat3 r;
  r.col(0) = Vec3(-sl * co, -sl * so, cl);   // north
  r.col(1) = Vec3(-so, co, 0.0);             // east
  r.col(2) = Vec3(-cl * co, -cl * so, -sl);  // down
  return r;
}

// Flight-path angle (positive up) and azimuth (clockwise from north) of a
// velocity expressed in local NED.
struct PathAngles {
  double fpa{0.0};      // [rad]
  double azimuth{0.0};  // [rad] in [0, 2 pi)
};

inline PathAngles ToPathAngles(const Vec3& v_L) {
  PathAngles a;
  const double horiz = std::hypot(v_L.x(), v_L.y());
  a.fpa = std::atan2(-v_L.z(), horiz);
  a.azimuth = std::atan2(v_L.y(), v_L.x());
  if (a.azimuth < 0.0) a.azimuth += 2.0 * kPi;
  return a;
}

}  // namespace edl
