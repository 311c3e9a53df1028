#include "edl/aero/aero_config.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace edl::aero {
namespace {

constexpr config::Range kAnyFinite{};

Vec3 ReadVec3(const config::Node& n, const std::string& key) {
  const std::vector<double> v = n.Numbers(key);
  if (v.size() != 3) n.FailKey(key, "expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
  return Vec3(v[0], v[1], v[2]);
}

BridgingConfig ParseBridging(const config::Node& n) {
  BridgingConfig b;
  const auto c = n.OptionalChild("bridging");
  if (!c) return b;
  const std::string kind = c->OneOf("kind", {"sine_squared", "erf_log"}, "sine_squared");
  b.kind = kind == "erf_log" ? BridgingKind::kErfLog : BridgingKind::kSineSquared;
  b.kn_continuum = c->Number("kn_continuum", b.kn_continuum, config::kPositive);
  b.kn_free_molecular = c->Number("kn_free_molecular", b.kn_free_molecular, config::kPositive);
  if (!(b.kn_continuum < b.kn_free_molecular)) c->FailKey("kn_free_molecular", "must be > kn_continuum");
  c->Finish();
  return b;
}

SutherlandViscosity ParseViscosity(const config::Node& n) {
  SutherlandViscosity v;
  const auto c = n.OptionalChild("viscosity");
  if (!c) return v;
  const std::string gas = c->OneOf("gas", {"co2", "air", "custom"}, "co2");
  if (gas == "air") v = {1.716e-5, 273.0, 111.0};
  if (gas == "custom") {
    v.mu0 = c->Number("mu0_pa_s", config::kPositive);
    v.t0 = c->Number("t0_k", config::kPositive);
    v.s = c->Number("sutherland_k", config::kPositive);
  }
  c->Finish();
  return v;
}

// Reads the keys of one model (not `model`, which the caller read).
std::unique_ptr<AeroModel> Build(const config::Node& n, const std::string& model) {
  if (model == "sum") {
    std::vector<std::unique_ptr<AeroModel>> parts;
    for (const config::Node& p : n.Sequence("parts")) parts.push_back(ParseAeroModel(p));
    if (parts.empty()) n.FailKey("parts", "needs at least one model");
    return std::make_unique<SumAero>(std::move(parts));
  }
  const AeroReference ref = ParseAeroReference(n);
  if (model == "constant_cd") {
    ConstantDragConfig c;
    c.ref = ref;
    c.cd = n.Number("cd", config::kNonNegative);
    return std::make_unique<ConstantDrag>(c);
  }
  if (model == "mach_table") {
    MachTableDragConfig c;
    c.ref = ref;
    const std::string path = n.File("cd_table");
    try {
      c.cd = ReadMachCdCsv(path);
    } catch (const std::invalid_argument& e) {
      n.FailKey("cd_table", e.what());
    }
    return std::make_unique<MachTableDrag>(std::move(c));
  }
  if (model == "linear") {
    LinearAxisymmetricConfig c;
    c.ref = ref;
    c.ca0 = n.Number("ca0", kAnyFinite);
    c.cn_alpha = n.Number("cn_alpha_per_rad", 0.0, kAnyFinite);
    c.cm_alpha = n.Number("cm_alpha_per_rad", 0.0, kAnyFinite);
    c.cmq = n.Number("cmq", 0.0, kAnyFinite);
    c.cm0 = n.Number("cm0", 0.0, kAnyFinite);
    return std::make_unique<LinearAxisymmetric>(c);
  }
  if (model == "table") {
    AxisymmetricTableConfig c;
    c.ref = ref;
    try {
      c.continuum = ReadCoefficientCsv(n.File("table"));
    } catch (const std::invalid_argument& e) {
      n.FailKey("table", e.what());
    }
    if (const auto fm = n.OptionalFile("free_molecular_table")) {
      try {
        c.free_molecular = ReadCoefficientCsv(*fm);
        c.has_free_molecular = true;
      } catch (const std::invalid_argument& e) {
        n.FailKey("free_molecular_table", e.what());
      }
    }
    c.bridging = ParseBridging(n);
    c.viscosity = ParseViscosity(n);
    c.cmq = n.Number("cmq", 0.0, kAnyFinite);
    return std::make_unique<AxisymmetricTable>(std::move(c));
  }
  if (model == "sphere_cone") {
    SphereConeConfig c;
    c.ref = ref;
    c.nose_radius = n.Number("nose_radius_m", c.nose_radius, config::kPositive);
    c.half_angle = n.Number("half_angle_deg", c.half_angle * kRadToDeg, {0.0, 90.0, true, true}) * kDegToRad;
    c.base_radius = n.Number("base_radius_m", c.base_radius, config::kPositive);
    c.wall_temperature = n.Number("wall_temperature_k", c.wall_temperature, config::kPositive);
    c.n_meridian = static_cast<int>(n.Integer("n_meridian", c.n_meridian, 4, 4096));
    c.n_azimuth = static_cast<int>(n.Integer("n_azimuth", c.n_azimuth, 4, 4096));
    c.bridging = ParseBridging(n);
    c.viscosity = ParseViscosity(n);
    return std::make_unique<SphereCone>(std::move(c));
  }
  if (model == "parachute") {
    ParachuteConfig c;
    c.ref = ref;
    c.nominal_diameter = n.Number("diameter_m", 0.0, config::kNonNegative);
    const bool has_cd = n.Has("cd"), has_table = n.Has("cd_table");
    if (has_cd == has_table) n.Fail("a parachute needs exactly one of 'cd' and 'cd_table'");
    if (has_cd) {
      c.cd = Table1D({0.0}, {n.Number("cd", config::kNonNegative)});
    } else {
      try {
        c.cd = ReadMachCdCsv(n.File("cd_table"));
      } catch (const std::invalid_argument& e) {
        n.FailKey("cd_table", e.what());
      }
    }
    c.deploy_time = n.Number("deploy_time_s", std::numeric_limits<double>::infinity(), kAnyFinite);
    c.inflation_time = n.Number("inflation_time_s", c.inflation_time, config::kPositive);
    c.inflation_exponent = n.Number("inflation_exponent", c.inflation_exponent, config::kPositive);
    return std::make_unique<Parachute>(std::move(c));
  }
  // damping
  DampingDerivativesConfig c;
  c.ref = ref;
  c.span = n.Number("span_m", config::kPositive);
  c.chord = n.Number("chord_m", config::kPositive);
  c.clp = n.Number("clp", 0.0, kAnyFinite);
  c.cmq = n.Number("cmq", 0.0, kAnyFinite);
  c.cnr = n.Number("cnr", 0.0, kAnyFinite);
  c.cd = n.Number("cd", 0.0, config::kNonNegative);
  return std::make_unique<DampingDerivatives>(c);
}

}  // namespace

AeroReference ParseAeroReference(const config::Node& parent) {
  AeroReference r;
  const auto n = parent.OptionalChild("reference");
  if (!n) return r;
  r.ref_area = n->Number("area_m2", r.ref_area, config::kPositive);
  r.ref_length = n->Number("length_m", r.ref_length, config::kPositive);
  if (n->Has("mrp_m")) r.mrp_B = ReadVec3(*n, "mrp_m");
  if (n->Has("q_BR")) {
    const std::vector<double> q = n->Numbers("q_BR");
    if (q.size() != 4) n->FailKey("q_BR", "expected 4 numbers [w, x, y, z] (Hamilton, scalar first)");
    Quat qq(q[0], q[1], q[2], q[3]);
    const double norm = qq.norm();
    if (!(std::abs(norm - 1.0) < 1e-6)) n->FailKey("q_BR", "must be a unit quaternion (norm " + std::to_string(norm) + ")");
    qq.normalize();
    r.q_BR = qq;
  }
  n->Finish();
  return r;
}

std::unique_ptr<AeroModel> ParseAeroModel(const config::Node& aero_node) {
  const std::string model = aero_node.OneOf(
      "model", {"constant_cd", "mach_table", "linear", "table", "sphere_cone", "parachute", "damping", "sum"});
  // Coefficient multiplier of this model (a sum's scales all its parts, on
  // top of each part's own); 1 builds the model unwrapped.
  const double scale = aero_node.Number("scale", 1.0, config::kPositive);
  std::unique_ptr<AeroModel> m;
  try {
    m = Build(aero_node, model);
    if (scale != 1.0) m = std::make_unique<ScaledAero>(std::move(m), scale);
  } catch (const std::invalid_argument& e) {
    aero_node.Fail(e.what());
  }
  aero_node.Finish();
  return m;
}

void RequireAtmosphere(const AeroModel& model, bool have_atmosphere, const config::Node& where) {
  if (have_atmosphere || !NeedsAtmosphere(model)) return;
  where.Fail("has an aerodynamics model (" + std::string(model.Name()) +
             ") but the scenario has no atmosphere: add an 'atmosphere' section");
}

}  // namespace edl::aero
