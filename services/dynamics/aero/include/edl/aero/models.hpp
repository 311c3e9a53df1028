// The aerodynamics model catalogue. Each model is built from a plain config
// struct and is const afterwards; Evaluate is a const function of FlowInput.
// Constructors throw std::invalid_argument naming the model and field.
//
// References:
//  - Modified Newtonian pressure, Cp = Cp_max sin^2(theta), with Cp_max the
//    stagnation pressure coefficient behind a normal shock (Rayleigh pitot
//    formula): Anderson, J. D., "Hypersonic and High-Temperature Gas
//    Dynamics", 2nd ed., AIAA 2006, sec. 3.2 and eq. (3.15).
//  - Free-molecular diffuse-reflection pressure and shear on a surface
//    element: Schaaf, S. A. and Chambre, P. L., "Flow of Rarefied Gases",
//    Princeton 1958 (also Bird, "Molecular Gas Dynamics and the Direct
//    Simulation of Gas Flows", Oxford 1994, sec. 7.3).
//  - Knudsen bridging between continuum and free-molecular coefficients:
//    Wilmoth, R. G., Blanchard, R. C. and Moss, J. N., "Rarefied Transitional
//    Bridging of Blunt Body Aerodynamics", 21st Int. Symp. on Rarefied Gas
//    Dynamics, 1998 (NASA NTRS 20040095951), which discusses both forms used
//    here: the sine-squared function F = sin^2(pi (3/8 + log10(Kn)/8)) for
//    1e-3 < Kn < 10, and the erf-log function
//    F = 0.5 (1 + erf(c log10(Kn / Kn_mid))). Our erf-log parameterisation:
//    Kn_mid = sqrt(kn_continuum kn_free_molecular), c = 4 / log10(kn_fm / kn_c)
//    (F = 0.0023 and 0.9977 at the two bounds); the published fits calibrate
//    Kn_mid and the width to DSMC data per vehicle class.
//  - Mean free path (hard-sphere, Chapman-Enskog): lambda = (mu / rho)
//    sqrt(pi / (2 R T)), mu by Sutherland's law (White, F. M., "Viscous Fluid
//    Flow", 3rd ed., Table 1-2: CO2 mu0 = 1.370e-5 Pa s, T0 = 273 K,
//    S = 222 K; air 1.716e-5, 273 K, 111 K).
//  - Damping derivatives of the tumbling brick: NASA/TM-2015-218675,
//    "Check-Cases for Verification of 6-Degree-of-Freedom Flight Vehicle
//    Simulations" (Murri et al.), the tumbling brick with aerodynamic damping (Clp, Cmq, Cnr with reference
//    span b and chord c, nondimensional rates p b / 2V, q c / 2V, r b / 2V).
//  - Parachute inflation: the projected-area growth during inflation follows
//    a power of time (Knacke, T. W., "Parachute Recovery Systems Design
//    Manual", NWC TP 6575, 1992, ch. 5): CD S(t) = CD S (tau)^n,
//    tau = clamp((t - t_deploy) / t_inflation, 0, 1), n = inflation_exponent.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "edl/aero/aero.hpp"
#include "edl/aero/tables.hpp"

namespace edl::aero {

// --- gas properties and rarefaction -----------------------------------------

struct SutherlandViscosity {
  double mu0{1.370e-5};  // [Pa s] at t0 (CO2, White Table 1-2)
  double t0{273.0};      // [K]
  double s{222.0};       // [K] Sutherland constant
};
double Viscosity(const SutherlandViscosity& v, double temperature);
// [m] hard-sphere mean free path; NaN unless density, temperature, R > 0.
double MeanFreePath(const SutherlandViscosity& v, double density, double temperature, double gas_constant);

enum class BridgingKind { kSineSquared, kErfLog };
struct BridgingConfig {
  BridgingKind kind{BridgingKind::kSineSquared};
  double kn_continuum{1e-3};      // [-] F = 0 at and below (sine-squared); erf-log: -2 sigma point
  double kn_free_molecular{10.0};  // [-] F = 1 at and above (sine-squared); erf-log: +2 sigma point
};
// Free-molecular fraction F in [0, 1] (0 continuum, 1 free molecular),
// continuous and monotone in Kn. NaN Kn gives 0 (continuum). For the
// sine-squared kind the bounds are fixed to 1e-3 and 10 by the formula
// unless changed: F = sin^2(pi/2 * (log10 Kn - log10 kn_c) / (log10 kn_fm - log10 kn_c)),
// which is Wilmoth's formula exactly for the default bounds.
double BridgingFraction(const BridgingConfig& b, double knudsen);

// --- constant CD and Mach-table drag (force along -v_air at the MRP) --------

struct ConstantDragConfig {
  AeroReference ref;
  double cd{1.0};  // [-]
};
class ConstantDrag final : public AeroModel {
 public:
  explicit ConstantDrag(const ConstantDragConfig& c);
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "constant_cd"; }
 private:
  ConstantDragConfig c_;
};

struct MachTableDragConfig {
  AeroReference ref;
  Table1D cd;  // CD vs Mach; CSV "mach,cd" (ReadMachCdCsv)
};
class MachTableDrag final : public AeroModel {
 public:
  explicit MachTableDrag(MachTableDragConfig c);
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "mach_table"; }
 private:
  MachTableDragConfig c_;
};

// --- linearised axisymmetric -------------------------------------------------
// CA = ca0, CN = cn_alpha alpha_total, Cm = cm0 + cm_alpha alpha_total about Y_A,
// plus pitch/yaw damping Cm += cmq q L / (2 V), Cn += cmq r L / (2 V) with
// q, r the body rates about Y_A, Z_A (the same Cmq on both transverse axes).
// cm0 must be 0 for a truly axisymmetric body (its direction is undefined at
// alpha_total = 0); it is kept for trim studies and defaults to 0.
struct LinearAxisymmetricConfig {
  AeroReference ref;
  double ca0{1.5};       // [-]
  double cn_alpha{0.0};  // [1/rad]
  double cm_alpha{0.0};  // [1/rad]
  double cmq{0.0};       // [-] per nondimensional rate q L / 2V
  double cm0{0.0};       // [-]
};
class LinearAxisymmetric final : public AeroModel {
 public:
  explicit LinearAxisymmetric(const LinearAxisymmetricConfig& c);
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "linear"; }
 private:
  LinearAxisymmetricConfig c_;
};

// --- tabulated axisymmetric over (Mach, alpha_total) ------------------------
// Bilinear interpolation of CA, CN, Cm (Table2D, CSV "mach,alpha_deg,ca,cn,cm"),
// ends held. With a free-molecular table, coefficients are bridged:
// C = C_cont + F(Kn) (C_fm - C_cont), Kn = lambda / ref_length.
struct AxisymmetricTableConfig {
  AeroReference ref;
  CoefficientTable continuum;
  bool has_free_molecular{false};
  CoefficientTable free_molecular;
  BridgingConfig bridging;
  SutherlandViscosity viscosity;
  double cmq{0.0};  // [-] damping, as in LinearAxisymmetric
};
class AxisymmetricTable final : public AeroModel {
 public:
  explicit AxisymmetricTable(AxisymmetricTableConfig c);
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "table"; }
 private:
  AxisymmetricTableConfig c_;
};

// --- hypersonic sphere-cone (modified Newtonian + free-molecular) ----------
// Forebody only (no backshell: once the flow reaches the base, beyond about
// alpha_total = 90 deg + (90 deg - half_angle), results are not meaningful):
// spherical nose of radius nose_radius tangent to a cone of
// half-angle half_angle ending at base_radius. Nose tip on the symmetry axis
// at the origin of R, the body extends toward -X_R. Reference area pi rb^2
// and length 2 rb are set by the constructor (config ref_area/ref_length
// are overwritten); moments are about the MRP = nose tip.
// Continuum: Cp = Cp_max sin^2(theta) on windward elements (0 in the
// shadow), Cp_max from the Rayleigh pitot formula at the local gamma and
// Mach (Newtonian 2 below Mach 1 is NOT applied: below Mach 1 the formula
// is evaluated with the isentropic stagnation pressure instead).
// Free molecular: Schaaf & Chambre diffuse reflection with full
// accommodation and wall temperature wall_temperature, on every element.
// The surface is integrated numerically with n_meridian x n_azimuth panels
// (midpoint rule in the meridian arc length and azimuth).
struct SphereConeConfig {
  AeroReference ref;
  double nose_radius{0.6638};     // [m] Pathfinder: 0.6638 m
  double half_angle{70.0 * kDegToRad};  // [rad]
  double base_radius{1.325};      // [m] Pathfinder: 2.65 m diameter
  double wall_temperature{300.0};  // [K] for the free-molecular re-emission
  int n_meridian{24};             // panels along the generator (24: CA within 1e-4 of the closed form)
  int n_azimuth{24};              // panels around the axis
  BridgingConfig bridging;
  SutherlandViscosity viscosity;
};
struct SphereConeCoefficients {
  double ca{0}, cn{0}, cm{0};  // aerodynamic frame, about the nose tip
};
class SphereCone final : public AeroModel {
 public:
  explicit SphereCone(SphereConeConfig c);
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "sphere_cone"; }

  // The two limits on their own (alpha in [0, pi]).
  SphereConeCoefficients Newtonian(double alpha_total, double cp_max) const;
  // speed_ratio = V / sqrt(2 R T); wall_ratio = T_wall / T.
  SphereConeCoefficients FreeMolecular(double alpha_total, double speed_ratio, double wall_ratio) const;
  const AeroReference& reference() const { return c_.ref; }

 private:
  struct Panel {
    Vec3 centre;   // [m] in R
    Vec3 normal;   // outward unit normal in R
    double area;   // [m^2]
  };
  SphereConeConfig c_;
  std::vector<Panel> panels_;
};
// Stagnation pressure coefficient behind a normal shock (Rayleigh pitot)
// for mach >= 1; the isentropic value for 0 < mach < 1.
double StagnationPressureCoefficient(double mach, double gamma);

// --- parachute ---------------------------------------------------------------
// Drag along -v_air at the attach point (ref.mrp_B) with
// CD(M) S tau(t)^n; zero before deploy_time. ref.ref_area is the nominal
// area (set from nominal_diameter if that is > 0: pi D^2 / 4).
struct ParachuteConfig {
  AeroReference ref;
  double nominal_diameter{0.0};     // [m] 0: use ref.ref_area
  Table1D cd;                       // CD vs Mach (one row = constant)
  double deploy_time{0.0};          // [s] default used by Evaluate(in)
  double inflation_time{1.0};       // [s] > 0
  double inflation_exponent{2.0};   // [-] > 0
};
class Parachute final : public AeroModel {
 public:
  explicit Parachute(ParachuteConfig c);
  AeroOutput Evaluate(const FlowInput& in) const override { return Evaluate(in, c_.deploy_time); }
  // With the deploy time decided at run time (e.g. by the state machine).
  AeroOutput Evaluate(const FlowInput& in, double deploy_time) const;
  // tau(t)^n in [0, 1].
  double AreaFraction(double t, double deploy_time) const;
  std::string_view Name() const override { return "parachute"; }
 private:
  ParachuteConfig c_;
};

// --- damping derivatives (NESC tumbling brick) -------------------------------
// Body-axis (R) moments L = qbar S b Clp p b/(2V), M = qbar S c Cmq q c/(2V),
// N = qbar S b Cnr r b/(2V), plus an optional drag cd along -v_air. Zero at
// V = 0.
struct DampingDerivativesConfig {
  AeroReference ref;  // ref_area S; ref_length unused
  double span{1.0};   // [m] b (set from the check case)
  double chord{1.0};  // [m] c
  double clp{0.0}, cmq{0.0}, cnr{0.0};
  double cd{0.0};
};
class DampingDerivatives final : public AeroModel {
 public:
  explicit DampingDerivatives(const DampingDerivativesConfig& c);
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "damping"; }
 private:
  DampingDerivativesConfig c_;
};

// --- sum of models (e.g. aeroshell + parachute on one body) ------------------
class SumAero final : public AeroModel {
 public:
  explicit SumAero(std::vector<std::unique_ptr<AeroModel>> parts);
  // Forces and moments summed; mach, qbar, knudsen, alpha and coefficients
  // are those of the first part.
  AeroOutput Evaluate(const FlowInput& in) const override;
  std::string_view Name() const override { return "sum"; }
  const std::vector<std::unique_ptr<AeroModel>>& parts() const { return parts_; }
 private:
  std::vector<std::unique_ptr<AeroModel>> parts_;
};

// --- scaled model (aerodynamic dispersion) -----------------------------------
// Every force and moment coefficient of the wrapped model times `scale`:
// f_B, m_B, ca, cn, cm and cd multiplied (m_B = R M_A + mrp_B x f_B is
// linear in the coefficients, so the moment about the reference point scales
// alike); mach, qbar, knudsen and alpha_total are the model's. The
// aerodynamic-coefficient multiplier of Monte Carlo EDL dispersions (the
// scenario key `scale` of an aero map).
class ScaledAero final : public AeroModel {
 public:
  // Throws std::invalid_argument if model is null or scale is not finite and > 0.
  ScaledAero(std::unique_ptr<AeroModel> model, double scale);
  AeroOutput Evaluate(const FlowInput& in) const override;
  // The wrapped model's name and atmosphere need.
  std::string_view Name() const override { return model_->Name(); }
  bool NeedsAtmosphere() const override { return model_->NeedsAtmosphere(); }
  const AeroModel& model() const { return *model_; }
  double scale() const { return scale_; }
 private:
  std::unique_ptr<AeroModel> model_;
  double scale_;
};

}  // namespace edl::aero
