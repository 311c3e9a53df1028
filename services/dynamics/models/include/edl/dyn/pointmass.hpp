// 3-DOF point-mass translational dynamics in the planet-centred inertial
// frame N over a spherical planet rotating about +z of N.
//
//   dp/dt = v
//   dv/dt = -gm p / |p|^3 + D / m
//   D     = -1/2 rho(h) |v_air| v_air (CD(Mach) S_ref + sum_i cd_i A_i f_i(t))
//   v_air = v - w x p - wind_N        (the atmosphere co-rotates with the planet)
//   h     = |p| - reference_radius    (sphere), Mach = |v_air| / a(h)
//   f_i   = clamp((t - t_deploy_i) / inflation_time_i, 0, 1)  (linear inflation)
//
// Integrated with the classic fixed-step fourth-order Runge-Kutta method
// (e.g. Press et al., Numerical Recipes, 3rd ed., sec. 17.1) using `substeps`
// equal sub-steps per Step(). Mass is constant (no thrusters yet).
//
// Constants: Mars GM, mean radius and rotation rate from the NSSDC Mars Fact
// Sheet (see /work/shared/reference/mars-and-pathfinder.md); Pathfinder
// reference area 5.526 m^2 (Spencer et al., J. Spacecraft and Rockets 36(3),
// 1999).
#pragma once

#include "edl/dyn/local_atmosphere.hpp"
#include "edl/dyn/mach_table.hpp"
#include "edl/math.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace edl::dyn {

// Mars by default (NSSDC). gm == 0 is allowed and switches gravity off.
struct PlanetConfig {
  double gm{4.282837e13};           // [m^3/s^2] >= 0
  double reference_radius{3389.5e3};  // [m] > 0, altitude datum (mean radius)
  double rotation_rate{7.088218e-5};  // [rad/s] about +z of N, finite (0 = not rotating)
};

struct Parachute {
  std::string name;
  double cd{0.0};              // [-] > 0, on area
  double area{0.0};            // [m^2] > 0
  double inflation_time{0.0};  // [s] >= 0, 0 = fully open at deployment
};

struct PointMassConfig {
  PlanetConfig planet;
  double reference_area{5.526};  // [m^2] > 0, Pathfinder aeroshell
  MachTable cd_table;            // must not be empty
  std::vector<Parachute> parachutes;
  int substeps{10};  // >= 1 RK4 sub-steps per Step()
};

struct PointMassState {
  Vec3 p_N{Vec3::Zero()};  // [m] position in N
  Vec3 v_N{Vec3::Zero()};  // [m/s] inertial velocity in N
  double mass{0.0};        // [kg] > 0
};

struct StepInputs {
  LocalAtmosphere atmosphere;
  // [s] deployment time per parachute (same order as the config), NaN = not
  // deployed. Empty = none deployed; otherwise the size must match.
  std::vector<double> parachute_deploy_time;
};

class PointMassDynamics {
 public:
  // Throws std::invalid_argument naming the offending field.
  explicit PointMassDynamics(PointMassConfig config);

  struct Derivative {
    Vec3 dp_N;     // [m/s]
    Vec3 dv_N;     // [m/s^2]
    double dmass;  // [kg/s] (0 here)
  };

  struct Loads {
    Vec3 f_aero_N;     // [N] aerodynamic force (drag), in N
    Vec3 a_sensed_N;   // [m/s^2] non-gravitational acceleration f_aero / m, in N
    double cd;         // [-] aeroshell CD(Mach)
    double drag_area;  // [m^2] CD S_ref + deployed parachutes' cd A f
    double mach;       // [-] |v_air| / a
    double qbar;       // [Pa] 1/2 rho |v_air|^2
  };

  struct Effort {
    std::uint32_t rhs_evals;
    std::uint32_t substeps;
  };

  // Aerodynamic loads at state and time t. Throws std::invalid_argument on
  // bad inputs (non-positive mass, mismatched parachute_deploy_time size).
  Loads EvaluateLoads(const PointMassState& state, double t, const StepInputs& inputs) const;

  // State derivative (the RK4 right-hand side). Throws like EvaluateLoads.
  Derivative EvaluateDerivative(const PointMassState& state, double t,
                                const StepInputs& inputs) const;

  // Advances from t to t + dt (dt > 0, finite) with `substeps` RK4 sub-steps.
  // Deterministic: the same inputs give bit-identical outputs. effort may be
  // null. Throws std::invalid_argument on bad inputs.
  PointMassState Step(const PointMassState& state, double t, double dt, const StepInputs& inputs,
                      Effort* effort) const;

  const PointMassConfig& config() const { return config_; }

 private:
  void CheckInputs(const PointMassState& state, const StepInputs& inputs) const;
  Loads LoadsUnchecked(const PointMassState& state, double t, const StepInputs& inputs) const;
  Derivative DerivativeUnchecked(const PointMassState& state, double t,
                                 const StepInputs& inputs) const;

  PointMassConfig config_;
};

}  // namespace edl::dyn
