// The nominal trajectory of a body, for the Oracle's look-ahead: "the
// footprints the instruments will need over a look-ahead horizon from the
// nominal scenario and the current position and velocity" (DSENDS terrain
// server: Balaram et al., IEEE Aerospace 2002; Jain et al., "Terrain modeling
// and simulation for DSENDS", AIAA 2004). The Oracle moves the body's current
// state by the nominal trajectory's motion over the horizon,
//   p(t + tau) = p(t) + [p_nom(t + tau) - p_nom(t)],
//   v(t + tau) = v(t) + [v_nom(t + tau) - v_nom(t)],
//   q(t + tau) = q_nom(t + tau) q_nom(t)^-1 q(t),
// so a deceleration on the parachute, a turn or an attitude change that the
// nominal flies is predicted, and the body's departure from the nominal is
// kept. Without a nominal the Oracle holds the velocity and the attitude
// (straight line).
//
// Interpolation between samples: position cubic Hermite with the samples'
// velocities (exact for motion of constant acceleration), velocity linear,
// attitude slerp. Outside [t0, t1] the motion continues in a straight line
// from the nearest end, attitude held.
//
// File: a CSV with a header naming at least t_s, x_m, y_m, z_m, vx_mps,
// vy_mps, vz_mps (inertial frame N), lat_deg, lon_deg and yaw_deg, pitch_deg,
// roll_deg (3-2-1 Euler angles of the body relative to local north-east-down)
// in any order, other columns ignored: a run's telemetry/<body>.csv is one,
// and tools/nominal_trajectory.py thins one to a small file.
#pragma once

#include <string>
#include <vector>

#include "edl/math.hpp"

namespace edl::terrain {

struct NominalSample {
  double t{0.0};               // [s]
  Vec3 p_PB_P{Vec3::Zero()};   // [m] planet-fixed
  Vec3 v_PB_P{Vec3::Zero()};   // [m/s] relative to the planet, frame P
  Quat q_PB{Quat::Identity()}; // attitude B to P
};

class NominalTrajectory {
 public:
  // Throws std::invalid_argument naming the sample: fewer than 2 samples,
  // times not strictly increasing, or a non-finite value.
  explicit NominalTrajectory(std::vector<NominalSample> samples);
  NominalSample At(double t) const;
  double t0() const { return s_.front().t; }
  double t1() const { return s_.back().t; }
  std::size_t size() const { return s_.size(); }

 private:
  std::vector<NominalSample> s_;
};

// Reads a nominal trajectory file (see above) of a run over a planet turning
// at rotation_rate [rad/s] about +z (R_NP = Rz(rotation_rate t)). Throws
// std::runtime_error "<path>:<line>: ..." for a missing file, a missing
// column, a malformed or non-finite value, or times not increasing.
NominalTrajectory ReadNominalTrajectory(const std::string& path, double rotation_rate);

}  // namespace edl::terrain
