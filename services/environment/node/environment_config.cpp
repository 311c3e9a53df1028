#include "environment_config.hpp"

#include <stdexcept>

#include "edl/env/blended_atmosphere.hpp"
#include "edl/env/climatology.hpp"
#include "edl/env/exponential_atmosphere.hpp"
#include "edl/env/flight_condition.hpp"
#include "edl/env/glenn_mars_atmosphere.hpp"
#include "edl/env/scaled_atmosphere.hpp"
#include "edl/env/us1976_atmosphere.hpp"
#include "edl/env/wind_models.hpp"
#include "edl/rng.hpp"

namespace edl::env {
namespace {

ExponentialAtmosphereConfig ParseExponential(const std::optional<config::Node>& n) {
  ExponentialAtmosphereConfig c;
  if (!n) return c;
  c.rho0 = n->Number("rho0_kgpm3", c.rho0, config::kPositive);
  c.scale_height = n->Number("scale_height_m", c.scale_height, config::kPositive);
  c.temperature = n->Number("temperature_k", c.temperature, config::kPositive);
  c.gas_constant = n->Number("gas_constant", c.gas_constant, config::kPositive);
  c.gamma = n->Number("gamma", c.gamma, {1.0, 2.0, true, false});
  n->Finish();
  return c;
}

GlennMarsAtmosphereConfig ParseGlenn(const std::optional<config::Node>& n) {
  GlennMarsAtmosphereConfig c;
  if (!n) return c;
  c.gamma = n->Number("gamma", c.gamma, {1.0, 2.0, true, false});
  c.max_alt = n->Number("max_alt_m", c.max_alt, config::kPositive);
  n->Finish();
  return c;
}

MarsSolarTimeConfig ParseSolarTime(const std::optional<config::Node>& n) {
  MarsSolarTimeConfig c;
  if (!n) return c;
  c.ls0_deg = n->Number("ls0_deg", c.ls0_deg, {0.0, 360.0, false, true});
  c.mst0_h = n->Number("mst0_h", c.mst0_h, {0.0, 24.0, false, true});
  c.sol = n->Number("sol_s", c.sol, config::kPositive);
  c.year = n->Number("year_s", c.year, config::kPositive);
  n->Finish();
  return c;
}

std::shared_ptr<const ClimatologyTable> LoadTable(const config::Node& n, const std::string& key) {
  const std::string path = n.File(key);
  try {
    return ClimatologyTable::FromCsvFile(path);
  } catch (const std::invalid_argument& e) {
    n.FailKey(key, e.what());
  }
}

std::shared_ptr<const AtmosphereModel> ParseTableAtmosphere(const config::Node& n, const MarsSolarTimeConfig& time,
                                                           std::uint64_t seed,
                                                           std::shared_ptr<const ClimatologyTable>& table_out) {
  TableAtmosphereConfig c;
  c.table = LoadTable(n, "file");
  table_out = c.table;
  c.time = time;
  c.gamma = n.Number("gamma", c.gamma, {1.0, 2.0, true, false});
  c.density_factor = n.Number("density_factor", c.density_factor, config::kPositive);
  if (const auto p = n.OptionalChild("perturbation")) {
    auto& q = c.perturbation;
    q.sigma_bias = p->Number("sigma_bias", q.sigma_bias, config::kNonNegative);
    q.sigma_wave = p->Number("sigma_wave", q.sigma_wave, config::kNonNegative);
    q.n_waves = static_cast<int>(p->Integer("n_waves", q.n_waves, 1, 1000));
    q.min_wavelength = p->Number("min_wavelength_m", q.min_wavelength, config::kPositive);
    q.max_wavelength = p->Number("max_wavelength_m", q.max_wavelength, config::kPositive);
    if (q.max_wavelength < q.min_wavelength) p->FailKey("max_wavelength_m", "must be >= min_wavelength_m");
    p->Finish();
  }
  c.seed = DeriveSeed(seed, "atmosphere.table");
  n.Finish();
  return std::make_shared<TableAtmosphere>(std::move(c));
}

WindHarmonic ParseHarmonic(const std::optional<config::Node>& n) {
  WindHarmonic h;
  if (!n) return h;
  h.east_amplitude = n->Number("east_amplitude_mps", 0.0);
  h.north_amplitude = n->Number("north_amplitude_mps", 0.0);
  h.east_phase_h = n->Number("east_phase_h", 0.0, {0.0, 24.0, false, true});
  h.north_phase_h = n->Number("north_phase_h", 0.0, {0.0, 24.0, false, true});
  n->Finish();
  return h;
}

struct WindContext {
  EnvironmentConfig* cfg;
  std::shared_ptr<const ClimatologyTable> atmosphere_table;
  std::uint64_t seed;
};

std::shared_ptr<const WindModel> ParseWind(const config::Node& w, const WindContext& ctx, const std::string& path);

std::shared_ptr<const WindModel> BuildWind(const config::Node& w, const std::string& model, const WindContext& ctx,
                                           const std::string& path) {
  if (model == "none") return std::make_shared<NoWind>();
  if (model == "sum") {
    std::vector<std::shared_ptr<const WindModel>> parts;
    const auto seq = w.Sequence("parts");
    if (seq.empty()) w.FailKey("parts", "needs at least one wind model");
    for (std::size_t i = 0; i < seq.size(); ++i) {
      parts.push_back(ParseWind(seq[i], ctx, path + ".parts[" + std::to_string(i) + "]"));
    }
    return std::make_shared<SumWind>(std::move(parts));
  }
  const config::Node n = w.Child(model);
  std::shared_ptr<const WindModel> out;
  if (model == "sinusoid") {
    SinusoidWindConfig c;
    c.time = ctx.cfg->solar_time;
    c.mean_east = n.Number("mean_east_mps", 0.0);
    c.mean_north = n.Number("mean_north_mps", 0.0);
    c.diurnal = ParseHarmonic(n.OptionalChild("diurnal"));
    c.semidiurnal = ParseHarmonic(n.OptionalChild("semidiurnal"));
    c.growth_height = n.Number("growth_height_m", 0.0, config::kNonNegative);
    out = std::make_shared<SinusoidWind>(c);
  } else if (model == "fourier") {
    FourierWindConfig c;
    c.sigma = n.Number("sigma_mps", c.sigma, config::kNonNegative);
    c.fundamental_wavelength = n.Number("fundamental_wavelength_m", c.fundamental_wavelength, config::kPositive);
    c.harmonics = static_cast<int>(n.Integer("harmonics", c.harmonics, 1, 100000));
    c.spectral_slope = n.Number("spectral_slope", c.spectral_slope);
    c.seed = DeriveSeed(ctx.seed, path + ".fourier");
    out = std::make_shared<FourierWind>(c);
  } else if (model == "grid") {
    GridWindConfig c;
    try {
      c = GridWind::ReadCsv(n.File("file"));
    } catch (const std::invalid_argument& e) {
      n.FailKey("file", e.what());
    }
    c.region.centre_lat = n.Number("centre_lat_deg", {-89.0, 89.0}) * kDegToRad;
    c.region.centre_lon = n.Number("centre_lon_deg", {-360.0, 360.0}) * kDegToRad;
    c.region.half_east = n.Number("half_east_m", config::kPositive);
    c.region.half_north = n.Number("half_north_m", config::kPositive);
    c.region.alt_min = n.Number("alt_min_m");
    c.region.alt_max = n.Number("alt_max_m");
    c.taper_width = n.Number("taper_width_m", c.taper_width, config::kPositive);
    c.taper_alt = n.Number("taper_alt_m", c.taper_alt, config::kPositive);
    c.reference_radius = ctx.cfg->planet.reference_radius;
    ctx.cfg->wind_regions.push_back(c.region);
    try {
      out = std::make_shared<GridWind>(std::move(c));
    } catch (const std::invalid_argument& e) {
      n.Fail(e.what());
    }
  } else {  // table
    TableWindConfig c;
    c.time = ctx.cfg->solar_time;
    if (n.Has("file")) {
      c.table = LoadTable(n, "file");
    } else {
      c.table = ctx.atmosphere_table;
      if (!c.table) n.Fail("no 'file' and the atmosphere is not a table: name the climatology CSV");
    }
    out = std::make_shared<TableWind>(std::move(c));
  }
  n.Finish();
  return out;
}

std::shared_ptr<const WindModel> ParseWind(const config::Node& w, const WindContext& ctx, const std::string& path) {
  const std::string model = w.OneOf("model", {"none", "sinusoid", "fourier", "grid", "table", "sum"}, "none");
  std::shared_ptr<const WindModel> out;
  try {
    out = BuildWind(w, model, ctx, path);
  } catch (const std::invalid_argument& e) {
    w.Fail(e.what());
  }
  w.Finish();
  return out;
}

// Whether any body declares aerodynamics (read from the raw tree: these keys
// belong to the dynamics' parser).
std::string FirstBodyNeedingAir(const config::Node& root) {
  const YAML::Node v = root.yaml()["vehicle"];
  if (!v || !v.IsMap()) return {};
  const YAML::Node bodies = v["bodies"];
  if (!bodies || !bodies.IsSequence()) return {};
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const YAML::Node b = bodies[i];
    if (!b.IsMap()) continue;
    if (b["aero"] || b["cd_table"] || b["parachutes"]) {
      return b["name"] && b["name"].IsScalar() ? b["name"].as<std::string>() : "vehicle.bodies[" + std::to_string(i) + "]";
    }
  }
  return {};
}

}  // namespace

EnvironmentConfig ParseEnvironmentConfig(const config::Node& root, std::uint64_t seed) {
  EnvironmentConfig cfg;
  cfg.planet = ParsePlanet(root);
  ListBodies(root);
  std::shared_ptr<const ClimatologyTable> table;
  if (const auto a = root.OptionalChild("atmosphere")) {
    cfg.model_name = a->OneOf("model", {"exponential", "glenn", "glenn+exponential", "us1976", "table"});
    cfg.solar_time = ParseSolarTime(a->OptionalChild("solar_time"));
    const auto expo = ParseExponential(a->OptionalChild("exponential"));
    const auto glenn = ParseGlenn(a->OptionalChild("glenn"));
    // Like the sub-maps, accepted with any model (only glenn+exponential uses it).
    const double width = a->Number("blend_width_m", 10000.0, config::kPositive);
    // Density dispersion of whichever model is active (and of every model a
    // switch can select); with `table` it multiplies table.density_factor.
    cfg.density_factor = a->Number("density_factor", 1.0, config::kPositive);
    try {
      // Every model is built, so a state machine can switch to another at a
      // step boundary (CMD_SWITCH_MODEL, target "atmosphere", text = model).
      cfg.atmospheres["exponential"] = std::make_shared<ExponentialAtmosphere>(expo);
      cfg.atmospheres["glenn"] = std::make_shared<GlennMarsAtmosphere>(glenn);
      cfg.atmospheres["glenn+exponential"] = MakeGlennExponentialAtmosphere(glenn, expo, width);
      cfg.atmospheres["us1976"] = std::make_shared<US1976Atmosphere>();
      if (cfg.model_name == "table" || a->Has("table")) {
        cfg.atmospheres["table"] = ParseTableAtmosphere(a->Child("table"), cfg.solar_time, seed, table);
      }
      if (cfg.density_factor != 1.0) {  // 1: the models themselves, bit for bit
        for (auto& entry : cfg.atmospheres) {
          entry.second = std::make_shared<DensityScaledAtmosphere>(entry.second, cfg.density_factor);
        }
      }
      cfg.atmosphere = cfg.atmospheres.at(cfg.model_name);
    } catch (const std::invalid_argument& e) {
      a->Fail(e.what());
    }
    a->Finish();
  } else {
    cfg.model_name = "none";
    const std::string body = FirstBodyNeedingAir(root);
    if (!body.empty()) {
      root.Fail("body '" + body + "' has an aerodynamics model but the scenario has no 'atmosphere' section");
    }
  }
  if (auto w = root.OptionalChild("wind")) {
    cfg.wind = ParseWind(*w, {&cfg, table, seed}, "wind");
  } else {
    cfg.wind = std::make_shared<NoWind>();
  }
  return cfg;
}

}  // namespace edl::env
