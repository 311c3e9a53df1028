#include "edl/aero/models.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "validate.hpp"

namespace edl::aero {

double Viscosity(const SutherlandViscosity& v, double temperature) {
  return v.mu0 * std::pow(temperature / v.t0, 1.5) * (v.t0 + v.s) / (temperature + v.s);
}

double MeanFreePath(const SutherlandViscosity& v, double density, double temperature, double gas_constant) {
  if (!(density > 0.0) || !(temperature > 0.0) || !(gas_constant > 0.0)) {
    return density == 0.0 ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  }
  return Viscosity(v, temperature) / density * std::sqrt(kPi / (2.0 * gas_constant * temperature));
}

double BridgingFraction(const BridgingConfig& b, double knudsen) {
  if (std::isnan(knudsen)) return 0.0;
  if (knudsen <= 0.0) return 0.0;
  if (std::isinf(knudsen)) return 1.0;
  const double lc = std::log10(b.kn_continuum), lf = std::log10(b.kn_free_molecular);
  const double l = std::log10(knudsen);
  if (b.kind == BridgingKind::kSineSquared) {
    const double x = std::clamp((l - lc) / (lf - lc), 0.0, 1.0);
    const double s = std::sin(0.5 * kPi * x);
    return s * s;
  }
  const double x = (l - 0.5 * (lc + lf)) / (0.5 * (lf - lc));
  return 0.5 * (1.0 + std::erf(2.0 * x));
}

namespace {
void RequireBridging(std::string_view model, const BridgingConfig& b) {
  detail::RequirePositive(model, "bridging.kn_continuum", b.kn_continuum);
  detail::RequirePositive(model, "bridging.kn_free_molecular", b.kn_free_molecular);
  if (!(b.kn_continuum < b.kn_free_molecular)) {
    throw std::invalid_argument(std::string(model) + ": bridging.kn_continuum must be < kn_free_molecular");
  }
}
void RequireViscosity(std::string_view model, const SutherlandViscosity& v) {
  detail::RequirePositive(model, "viscosity.mu0", v.mu0);
  detail::RequirePositive(model, "viscosity.t0", v.t0);
  detail::RequirePositive(model, "viscosity.s", v.s);
}
// Transverse damping about Y_A and Z_A (shared by the axisymmetric models).
void AddDamping(AxisCoefficients& c, double cmq, const AeroFrame& frame, const FlowState& flow, double length) {
  if (cmq == 0.0 || !(flow.speed > 0.0)) return;
  const Vec3 w_A = frame.R_RA.transpose() * flow.w_R;
  const double k = length / (2.0 * flow.speed);
  c.cm += cmq * w_A.y() * k;
  c.cnn += cmq * w_A.z() * k;
}
}  // namespace

// --- ConstantDrag -----------------------------------------------------------
ConstantDrag::ConstantDrag(const ConstantDragConfig& c) : c_(c) {
  detail::RequireReference("constant_cd aero", c_.ref);
  if (!std::isfinite(c_.cd) || c_.cd < 0.0) throw std::invalid_argument("constant_cd aero: cd must be finite and >= 0");
}
AeroOutput ConstantDrag::Evaluate(const FlowInput& in) const {
  const FlowState f = ComputeFlowState(in, c_.ref);
  return ApplyDrag(c_.cd, c_.ref.ref_area, f, c_.ref);
}

// --- MachTableDrag ----------------------------------------------------------
MachTableDrag::MachTableDrag(MachTableDragConfig c) : c_(std::move(c)) {
  detail::RequireReference("mach_table aero", c_.ref);
  if (c_.cd.empty()) throw std::invalid_argument("mach_table aero: the CD table is empty");
  for (double v : c_.cd.y()) {
    if (v < 0.0) throw std::invalid_argument("mach_table aero: CD must be >= 0");
  }
}
AeroOutput MachTableDrag::Evaluate(const FlowInput& in) const {
  const FlowState f = ComputeFlowState(in, c_.ref);
  return ApplyDrag(c_.cd.Evaluate(f.mach), c_.ref.ref_area, f, c_.ref);
}

// --- LinearAxisymmetric -----------------------------------------------------
LinearAxisymmetric::LinearAxisymmetric(const LinearAxisymmetricConfig& c) : c_(c) {
  constexpr std::string_view m = "linear aero";
  detail::RequireReference(m, c_.ref);
  detail::RequireFinite(m, "ca0", c_.ca0);
  detail::RequireFinite(m, "cn_alpha", c_.cn_alpha);
  detail::RequireFinite(m, "cm_alpha", c_.cm_alpha);
  detail::RequireFinite(m, "cmq", c_.cmq);
  detail::RequireFinite(m, "cm0", c_.cm0);
}
AeroOutput LinearAxisymmetric::Evaluate(const FlowInput& in) const {
  const FlowState f = ComputeFlowState(in, c_.ref);
  const AeroFrame frame = ComputeAeroFrame(f.v_air_R);
  AxisCoefficients c;
  c.ca = c_.ca0;
  c.cn = c_.cn_alpha * frame.alpha_total;
  c.cm = c_.cm0 + c_.cm_alpha * frame.alpha_total;
  AddDamping(c, c_.cmq, frame, f, c_.ref.ref_length);
  return ApplyCoefficients(c, frame, f, c_.ref);
}

// --- AxisymmetricTable ------------------------------------------------------
AxisymmetricTable::AxisymmetricTable(AxisymmetricTableConfig c) : c_(std::move(c)) {
  constexpr std::string_view m = "table aero";
  detail::RequireReference(m, c_.ref);
  if (c_.continuum.empty()) throw std::invalid_argument("table aero: the continuum table is empty");
  if (c_.has_free_molecular && c_.free_molecular.empty()) {
    throw std::invalid_argument("table aero: the free-molecular table is empty");
  }
  detail::RequireFinite(m, "cmq", c_.cmq);
  RequireBridging(m, c_.bridging);
  RequireViscosity(m, c_.viscosity);
}
AeroOutput AxisymmetricTable::Evaluate(const FlowInput& in) const {
  const FlowState f = ComputeFlowState(in, c_.ref);
  const AeroFrame frame = ComputeAeroFrame(f.v_air_R);
  Coefficients3 k = c_.continuum.Evaluate(f.mach, frame.alpha_total);
  double kn = std::numeric_limits<double>::quiet_NaN();
  if (c_.has_free_molecular) {
    kn = MeanFreePath(c_.viscosity, in.density, in.temperature, in.gas_constant) / c_.ref.ref_length;
    const double w = BridgingFraction(c_.bridging, kn);
    if (w > 0.0) {
      const Coefficients3 fm = c_.free_molecular.Evaluate(f.mach, frame.alpha_total);
      k.ca += w * (fm.ca - k.ca);
      k.cn += w * (fm.cn - k.cn);
      k.cm += w * (fm.cm - k.cm);
    }
  }
  AxisCoefficients c;
  c.ca = k.ca;
  c.cn = k.cn;
  c.cm = k.cm;
  AddDamping(c, c_.cmq, frame, f, c_.ref.ref_length);
  AeroOutput o = ApplyCoefficients(c, frame, f, c_.ref);
  o.knudsen = kn;
  return o;
}

// --- Parachute --------------------------------------------------------------
Parachute::Parachute(ParachuteConfig c) : c_(std::move(c)) {
  constexpr std::string_view m = "parachute aero";
  if (c_.nominal_diameter != 0.0) {
    detail::RequirePositive(m, "nominal_diameter", c_.nominal_diameter);
    c_.ref.ref_area = 0.25 * kPi * c_.nominal_diameter * c_.nominal_diameter;
    c_.ref.ref_length = c_.nominal_diameter;
  }
  detail::RequireReference(m, c_.ref);
  if (c_.cd.empty()) throw std::invalid_argument("parachute aero: the CD table is empty");
  for (double v : c_.cd.y()) {
    if (v < 0.0) throw std::invalid_argument("parachute aero: CD must be >= 0");
  }
  if (std::isnan(c_.deploy_time)) throw std::invalid_argument("parachute aero: deploy_time is NaN");
  detail::RequirePositive(m, "inflation_time", c_.inflation_time);
  detail::RequirePositive(m, "inflation_exponent", c_.inflation_exponent);
}
double Parachute::AreaFraction(double t, double deploy_time) const {
  if (!(t >= deploy_time)) return 0.0;  // also before an infinite (never) deploy time
  const double tau = std::min(1.0, (t - deploy_time) / c_.inflation_time);
  return std::pow(tau, c_.inflation_exponent);
}
AeroOutput Parachute::Evaluate(const FlowInput& in, double deploy_time) const {
  const FlowState f = ComputeFlowState(in, c_.ref);
  const double frac = AreaFraction(in.t, deploy_time);
  return ApplyDrag(frac * c_.cd.Evaluate(f.mach), c_.ref.ref_area, f, c_.ref);
}

// --- DampingDerivatives -----------------------------------------------------
DampingDerivatives::DampingDerivatives(const DampingDerivativesConfig& c) : c_(c) {
  constexpr std::string_view m = "damping aero";
  detail::RequireReference(m, c_.ref);
  detail::RequirePositive(m, "span", c_.span);
  detail::RequirePositive(m, "chord", c_.chord);
  detail::RequireFinite(m, "clp", c_.clp);
  detail::RequireFinite(m, "cmq", c_.cmq);
  detail::RequireFinite(m, "cnr", c_.cnr);
  if (!std::isfinite(c_.cd) || c_.cd < 0.0) throw std::invalid_argument("damping aero: cd must be finite and >= 0");
}
AeroOutput DampingDerivatives::Evaluate(const FlowInput& in) const {
  const FlowState f = ComputeFlowState(in, c_.ref);
  AeroOutput o = ApplyDrag(c_.cd, c_.ref.ref_area, f, c_.ref);
  if (!(f.speed > 0.0)) return o;
  const double qs = f.qbar * c_.ref.ref_area;
  const double v2 = 2.0 * f.speed;
  const Vec3 m_R(qs * c_.span * c_.clp * f.w_R.x() * c_.span / v2, qs * c_.chord * c_.cmq * f.w_R.y() * c_.chord / v2,
                 qs * c_.span * c_.cnr * f.w_R.z() * c_.span / v2);
  o.m_B += c_.ref.q_BR.toRotationMatrix() * m_R;
  return o;
}

// --- SumAero ----------------------------------------------------------------
SumAero::SumAero(std::vector<std::unique_ptr<AeroModel>> parts) : parts_(std::move(parts)) {
  if (parts_.empty()) throw std::invalid_argument("sum aero: needs at least one part");
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    if (!parts_[i]) throw std::invalid_argument("sum aero: part " + std::to_string(i) + " is null");
  }
}
AeroOutput SumAero::Evaluate(const FlowInput& in) const {
  AeroOutput o = parts_.front()->Evaluate(in);
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    const AeroOutput p = parts_[i]->Evaluate(in);
    o.f_B += p.f_B;
    o.m_B += p.m_B;
  }
  return o;
}

// --- ScaledAero --------------------------------------------------------------
ScaledAero::ScaledAero(std::unique_ptr<AeroModel> model, double scale) : model_(std::move(model)), scale_(scale) {
  if (!model_) throw std::invalid_argument("scaled aero: model must not be null");
  detail::RequirePositive("scaled aero", "scale", scale_);
}
AeroOutput ScaledAero::Evaluate(const FlowInput& in) const {
  AeroOutput o = model_->Evaluate(in);
  o.f_B *= scale_;
  o.m_B *= scale_;
  o.ca *= scale_;
  o.cn *= scale_;
  o.cm *= scale_;
  o.cd *= scale_;
  return o;
}

}  // namespace edl::aero
