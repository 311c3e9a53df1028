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
#include "edl/time.hpp"

namespace edl {

struct PlanetParams {
  std::string name{"mars"};
  double gm{4.282837e13};             // [m^3/s^2]
  double reference_radius{3389.5e3};  // [m] sphere for altitude (mean radius)
  double equatorial_radius{3396.2e3}; // [m]
  double polar_radius{3376.2e3};      // [m]
  double rotation_rate{7.088218e-5};  // [rad/s] about +z of N
  double j2{1960.45e-6};
};

// `planet:` {preset: mars|earth, and optional overrides}. Mars figures: NSSDC
// Mars Fact Sheet (shared/reference); Earth: WGS-84.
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
std::vector<BodyInfo> ListBodies(const config::Node& root);

// Planet-relative kinematics of a point given its inertial state at time t.
struct Kinematics {
  Vec3 p_P, v_P;        // position and planet-relative velocity in P
  double lat, lon;      // [rad] areocentric
  double alt;           // [m] above the reference sphere
  double v_rel;         // [m/s]
  double fpa, azimuth;  // [rad]
};
Kinematics ComputeKinematics(const Vec3& p_N, const Vec3& v_N, double t, const PlanetParams& planet);

}  // namespace edl
