#include "edl/dyn/pointmass.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace edl::dyn {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& rule, double got) {
  std::ostringstream os;
  os.precision(17);
  os << "PointMassConfig." << field << " must be " << rule << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

PointMassDynamics::PointMassDynamics(PointMassConfig config) : config_(std::move(config)) {
  const PlanetConfig& pl = config_.planet;
  if (!(std::isfinite(pl.gm) && pl.gm >= 0.0)) Bad("planet.gm", "finite and >= 0", pl.gm);
  if (!PositiveFinite(pl.reference_radius)) {
    Bad("planet.reference_radius", "finite and > 0", pl.reference_radius);
  }
  if (!std::isfinite(pl.rotation_rate)) Bad("planet.rotation_rate", "finite", pl.rotation_rate);
  if (!PositiveFinite(config_.reference_area)) {
    Bad("reference_area", "finite and > 0", config_.reference_area);
  }
  if (config_.cd_table.empty()) {
    throw std::invalid_argument("PointMassConfig.cd_table must not be empty");
  }
  for (std::size_t i = 0; i < config_.parachutes.size(); ++i) {
    const Parachute& c = config_.parachutes[i];
    const std::string f = "parachutes[" + std::to_string(i) + "] ('" + c.name + "').";
    if (!PositiveFinite(c.cd)) Bad(f + "cd", "finite and > 0", c.cd);
    if (!PositiveFinite(c.area)) Bad(f + "area", "finite and > 0", c.area);
    if (!(std::isfinite(c.inflation_time) && c.inflation_time >= 0.0)) {
      Bad(f + "inflation_time", "finite and >= 0", c.inflation_time);
    }
  }
  if (config_.substeps < 1) Bad("substeps", ">= 1", config_.substeps);
}

void PointMassDynamics::CheckInputs(const PointMassState& state, const StepInputs& inputs) const {
  if (!PositiveFinite(state.mass)) {
    throw std::invalid_argument("PointMassState.mass must be finite and > 0 (got " +
                                std::to_string(state.mass) + ")");
  }
  const std::size_t n = inputs.parachute_deploy_time.size();
  if (n != 0 && n != config_.parachutes.size()) {
    throw std::invalid_argument("StepInputs.parachute_deploy_time has " + std::to_string(n) +
                                " entries for " + std::to_string(config_.parachutes.size()) +
                                " parachutes (empty = none deployed)");
  }
  const LocalAtmosphere& a = inputs.atmosphere;
  if (!(std::isfinite(a.density) && a.density >= 0.0)) {
    throw std::invalid_argument("StepInputs.atmosphere.density must be finite and >= 0");
  }
  if (!std::isfinite(a.alt0) || !std::isfinite(a.ddensity_dalt) ||
      !std::isfinite(a.speed_of_sound) || !std::isfinite(a.dspeed_of_sound_dalt) ||
      !a.wind_N.allFinite()) {
    throw std::invalid_argument("StepInputs.atmosphere has a non-finite field");
  }
}

PointMassDynamics::Loads PointMassDynamics::LoadsUnchecked(const PointMassState& s, double t,
                                                           const StepInputs& in) const {
  const Vec3 omega(0.0, 0.0, config_.planet.rotation_rate);
  const Vec3 v_air = s.v_N - omega.cross(s.p_N) - in.atmosphere.wind_N;
  const double speed = v_air.norm();
  const double alt = s.p_N.norm() - config_.planet.reference_radius;
  const double rho = in.atmosphere.DensityAt(alt);

  Loads l{};
  l.mach = speed / in.atmosphere.SpeedOfSoundAt(alt);
  l.cd = config_.cd_table.Evaluate(l.mach);
  l.drag_area = l.cd * config_.reference_area;
  for (std::size_t i = 0; i < in.parachute_deploy_time.size(); ++i) {
    const double td = in.parachute_deploy_time[i];
    if (std::isnan(td) || t < td) continue;  // not deployed (yet)
    const Parachute& c = config_.parachutes[i];
    const double f =
        c.inflation_time > 0.0 ? std::clamp((t - td) / c.inflation_time, 0.0, 1.0) : 1.0;
    l.drag_area += c.cd * c.area * f;
  }
  l.qbar = 0.5 * rho * speed * speed;
  l.f_aero_N = (-0.5 * rho * speed * l.drag_area) * v_air;
  l.a_sensed_N = l.f_aero_N / s.mass;
  return l;
}

PointMassDynamics::Derivative PointMassDynamics::DerivativeUnchecked(const PointMassState& s,
                                                                     double t,
                                                                     const StepInputs& in) const {
  const Loads l = LoadsUnchecked(s, t, in);
  Derivative d{};
  d.dp_N = s.v_N;
  d.dv_N = l.a_sensed_N;
  if (config_.planet.gm != 0.0) {
    const double r = s.p_N.norm();
    d.dv_N -= (config_.planet.gm / (r * r * r)) * s.p_N;
  }
  d.dmass = 0.0;
  return d;
}

PointMassDynamics::Loads PointMassDynamics::EvaluateLoads(const PointMassState& state, double t,
                                                          const StepInputs& inputs) const {
  CheckInputs(state, inputs);
  return LoadsUnchecked(state, t, inputs);
}

PointMassDynamics::Derivative PointMassDynamics::EvaluateDerivative(
    const PointMassState& state, double t, const StepInputs& inputs) const {
  CheckInputs(state, inputs);
  return DerivativeUnchecked(state, t, inputs);
}

PointMassState PointMassDynamics::Step(const PointMassState& state, double t, double dt,
                                       const StepInputs& inputs, Effort* effort) const {
  CheckInputs(state, inputs);
  if (!PositiveFinite(dt)) {
    throw std::invalid_argument("PointMassDynamics::Step: dt must be finite and > 0 (got " +
                                std::to_string(dt) + ")");
  }
  if (!std::isfinite(t)) throw std::invalid_argument("PointMassDynamics::Step: t must be finite");

  const int n = config_.substeps;
  const double h = dt / n;
  auto advance = [](const PointMassState& s, const Derivative& d, double dt_) {
    PointMassState o;
    o.p_N = s.p_N + dt_ * d.dp_N;
    o.v_N = s.v_N + dt_ * d.dv_N;
    o.mass = s.mass + dt_ * d.dmass;
    return o;
  };
  PointMassState y = state;
  for (int i = 0; i < n; ++i) {
    // Sub-step start time from the index, so no rounding accumulates.
    const double ti = t + i * h;
    const Derivative k1 = DerivativeUnchecked(y, ti, inputs);
    const Derivative k2 = DerivativeUnchecked(advance(y, k1, 0.5 * h), ti + 0.5 * h, inputs);
    const Derivative k3 = DerivativeUnchecked(advance(y, k2, 0.5 * h), ti + 0.5 * h, inputs);
    const Derivative k4 = DerivativeUnchecked(advance(y, k3, h), ti + h, inputs);
    const double w = h / 6.0;
    y.p_N += w * (k1.dp_N + 2.0 * k2.dp_N + 2.0 * k3.dp_N + k4.dp_N);
    y.v_N += w * (k1.dv_N + 2.0 * k2.dv_N + 2.0 * k3.dv_N + k4.dv_N);
    y.mass += w * (k1.dmass + 2.0 * k2.dmass + 2.0 * k3.dmass + k4.dmass);
  }
  if (effort != nullptr) {
    effort->substeps = static_cast<std::uint32_t>(n);
    effort->rhs_evals = 4u * static_cast<std::uint32_t>(n);
  }
  return y;
}

}  // namespace edl::dyn
