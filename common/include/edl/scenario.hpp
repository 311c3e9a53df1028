// Scenario sections that several services read: the planet, the time step and
// run mode, and the list of bodies (so every service knows how many samples of
// each per-body topic a step has). Each service parses its own section in its
// node library; `edl run` calls every parser before anything starts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "edl/config.hpp"
#include "edl/math.hpp"
#include "edl/planet.hpp"
#include "edl/time.hpp"
#include "edl/topics.hpp"

namespace edl {

struct PlanetParams {
  enum class Shape { kSphere, kEllipsoid };
  enum class Gravity { kPointMass, kJ2, kJ3 };
  std::string name{"mars"};
  double gm{4.282837e13};             // [m^3/s^2]
  Shape shape{Shape::kSphere};        // reference surface for altitude and latitude
  double reference_radius{3389.5e3};  // [m] radius of the sphere (shape kSphere)
  double equatorial_radius{3396.2e3}; // [m] ellipsoid semi-major axis; radius of the J terms
  double polar_radius{3376.2e3};      // [m] ellipsoid semi-minor axis
  double rotation_rate{7.088218e-5};  // [rad/s] about +z of N
  Gravity gravity{Gravity::kJ2};
  double j2{1960.45e-6};
  double j3{31.5e-6};
  double Flattening() const { return shape == Shape::kSphere ? 0.0 : 1.0 - polar_radius / equatorial_radius; }
  // The radius the sphere or the ellipsoid's equator has.
  double SurfaceRadius() const { return shape == Shape::kSphere ? reference_radius : equatorial_radius; }
};

// `planet:` {preset: mars|earth, shape: sphere|ellipsoid, sphere_radius_m,
// gravity: point_mass|j2|j3, gm_m3ps2, rotation_rate_radps}. Mars figures:
// NSSDC Mars Fact Sheet (shared/reference), default shape a sphere of the
// mean radius; Earth: WGS-84 (NIMA TR8350.2), default shape the ellipsoid.
PlanetParams ParsePlanet(const config::Node& root);

struct TimeParams {
  SimTimeNs dt{10'000'000};        // [ns] major step
  SimTimeNs max_time{0};           // [ns] safety limit: the run ends in error beyond it
};
TimeParams ParseTime(const config::Node& root);

struct BodyInfo {
  std::uint32_t id;
  std::string name;
};
// The bodies of `vehicle.bodies`, with ids 1..n in listed order (names only;
// the dynamics parses the rest).
// A name that becomes part of a file or folder name (the run name, body and
// instrument names: runs/<name>-..., telemetry/<body>.csv): 1 to 64 of
// [A-Za-z0-9_.-], not starting with '.', so it cannot leave the run folder
// ("../x"), hide itself or break an exec with its length. Throws a
// config::ConfigError on `node`'s `key` otherwise.
void RequireFileSafeName(const config::Node& node, const std::string& key, const std::string& value);

std::vector<BodyInfo> ListBodies(const config::Node& root);

// Planet-relative kinematics of a point given its inertial state at time t.
struct Kinematics {
  Vec3 p_P, v_P;        // position and planet-relative velocity in P
  Vec3 v_L;             // planet-relative velocity in local north-east-down
  double lat, lon;      // [rad] geodetic on an ellipsoid, areocentric on a sphere
  double alt;           // [m] above the reference surface (sphere or ellipsoid)
  double v_rel;         // [m/s]
  double fpa, azimuth;  // [rad]
};
// The planet as the models see it: its reference surface and its gravity.
PlanetShape ShapeOf(const PlanetParams& planet);
GravityConfig GravityOf(const PlanetParams& planet);

Kinematics ComputeKinematics(const Vec3& p_N, const Vec3& v_N, double t, const PlanetParams& planet);

// The scenario's `run.publish` (all | states | none; default all): which
// public topics go out for outside subscribers (topics.hpp).
Publish ParsePublish(const config::Node& scenario);

}  // namespace edl
