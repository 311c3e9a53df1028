// edl-terrain-sample: the heights of a scenario's terrain on a latitude /
// longitude grid, as CSV, for the campaign report (`edl report`, the shaded
// relief under the landing dispersion). The terrain is built by the terrain
// node's own parser (ParseTerrainConfig, services/terrain/node), so the
// surface is the one the run flew over; no DDS.
//
//   edl-terrain-sample SCENARIO.yaml [--seed N] --info
//   edl-terrain-sample SCENARIO.yaml [--seed N] --lat MIN MAX --lon MIN MAX
//                      --size NLAT NLON [--level auto|run|L] [--out FILE]
//
// Output: '# key=value' header lines (model, reference radius, seed, level,
// grid spacing, source, relief), then `lat_deg,lon_deg,height_m` rows,
// latitude-major (lat_min first, longitude fastest), height in metres above
// the planet's reference radius, `nan` where the terrain has no answer.
// Errors: one line "edl-terrain-sample: ..." on stderr, exit status 1 (2 for
// a bad command line).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "edl/config.hpp"
#include "edl/terrain/generator_source.hpp"
#include "edl/terrain/patch_cache.hpp"
#include "terrain_config.hpp"

namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr double kDeg = kPiD / 180.0;
constexpr std::int64_t kMaxSide = 4000;

// A bad command line (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Args {
  std::string scenario;
  std::int64_t seed{-1};
  bool info{false};
  std::vector<double> lat, lon;
  std::vector<std::int64_t> size;
  std::string level{"auto"};
  std::string out;
};

std::string Num(double v, int precision) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

int Run(const Args& a) {
  const edl::config::Document doc = edl::config::LoadFile(a.scenario);
  const edl::config::Node root = edl::config::RootOf(doc);
  const auto seed = a.seed >= 0 ? static_cast<std::uint64_t>(a.seed)
                                : static_cast<std::uint64_t>(root.Integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  const std::string model = root.Child("terrain").String("model");
  const edl::terrain::TerrainServiceConfig cfg = edl::terrain::ParseTerrainConfig(root, seed);
  const double R = cfg.planet.reference_radius;
  // Relief worth drawing: a DEM or synthetic terrain (a sphere or a tangent
  // plane is flat to the eye over a landing ellipse).
  const bool relief = model == "dem" || model == "synthetic";

  std::shared_ptr<const edl::terrain::TerrainSource> source = cfg.stack;
  int level = -1;
  double spacing = std::numeric_limits<double>::quiet_NaN();
  const bool grid = !a.info;
  if (grid) {
    if (a.lat.size() != 2 || a.lon.size() != 2 || a.size.size() != 2) {
      throw UsageError("give --lat MIN MAX, --lon MIN MAX and --size NLAT NLON (or --info)");
    }
    if (!(a.lat[0] < a.lat[1]) || !(a.lon[0] < a.lon[1])) throw UsageError("--lat and --lon need MIN < MAX");
    if (a.lat[0] < -90.0 || a.lat[1] > 90.0) throw UsageError("--lat outside [-90, 90] deg");
    if (a.lon[0] < -720.0 || a.lon[1] > 720.0) throw UsageError("--lon outside [-720, 720] deg");
    for (std::int64_t n : a.size) {
      if (n < 2 || n > kMaxSide) throw UsageError("--size: each side must be in [2, " + std::to_string(kMaxSide) + "]");
    }
    const double lat_mid = 0.5 * (a.lat[0] + a.lat[1]) * kDeg;
    const double dn = (a.lat[1] - a.lat[0]) * kDeg * R / static_cast<double>(a.size[0] - 1);
    const double de = (a.lon[1] - a.lon[0]) * kDeg * R * std::cos(lat_mid) / static_cast<double>(a.size[1] - 1);
    spacing = std::min(dn, de);
  }
  if (cfg.generator) {
    // Synthetic terrain: the run answers heights at terrain.synthetic.height_level
    // (default the pyramid's max_level). `auto` samples the same generator at the
    // coarsest level that still resolves the grid spacing (never finer than the
    // run's): the run's surface without the detail finer than a grid cell,
    // which would only alias (rocks under a 50 m cell).
    const edl::terrain::PyramidConfig& pyr = cfg.generator->Pyramid();
    int run_level = pyr.max_level;
    const YAML::Node s = root.yaml()["terrain"]["synthetic"];
    if (s && s["height_level"]) run_level = s["height_level"].as<int>();
    if (a.level == "run") {
      level = run_level;
    } else if (a.level == "auto") {
      level = grid ? std::min(run_level, edl::terrain::CoveringLevel(pyr, R, spacing)) : run_level;
    } else {
      std::size_t used = 0;
      try {
        level = std::stoi(a.level, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != a.level.size() || level < 0 || level > pyr.max_level) {
        throw UsageError("--level: expected auto, run or an integer in [0, " + std::to_string(pyr.max_level) +
                                    "], got '" + a.level + "'");
      }
    }
    source = std::make_shared<edl::terrain::GeneratorTerrainSource>(cfg.generator, level, R, "synthetic");
  } else if (a.level != "auto" && a.level != "run") {
    throw UsageError("--level applies to synthetic terrain only (this scenario's terrain.model is " + model + ")");
  }

  std::ostringstream head;
  head << "# edl-terrain-sample\n"
       << "# scenario=" << a.scenario << "\n"
       << "# model=" << model << "\n"
       << "# reference_radius_m=" << Num(R, 3) << "\n"
       << "# nominal_height_m=" << Num(cfg.nominal_height, 3) << "\n"
       << "# seed=" << seed << "\n"
       << "# level=" << level << "\n"
       << "# spacing_m=" << Num(spacing, 3) << "\n"
       << "# source=" << source->Describe() << "\n"
       << "# relief=" << (relief ? 1 : 0) << "\n";

  std::string body;
  if (grid) {
    const auto nlat = static_cast<std::size_t>(a.size[0]);
    const auto nlon = static_cast<std::size_t>(a.size[1]);
    std::vector<double> lats(nlat), lons(nlon), h(nlat * nlon);
    for (std::size_t i = 0; i < nlat; ++i) {
      lats[i] = a.lat[0] + (a.lat[1] - a.lat[0]) * static_cast<double>(i) / static_cast<double>(nlat - 1);
    }
    for (std::size_t j = 0; j < nlon; ++j) {
      lons[j] = a.lon[0] + (a.lon[1] - a.lon[0]) * static_cast<double>(j) / static_cast<double>(nlon - 1);
    }
    // Sources are thread-safe pure functions: rows in parallel.
    const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        for (std::size_t i = t; i < nlat; i += threads) {
          for (std::size_t j = 0; j < nlon; ++j) {
            const edl::terrain::TerrainAnswer ans = source->Query({lats[i] * kDeg, lons[j] * kDeg});
            h[i * nlon + j] = ans.valid ? ans.height : std::numeric_limits<double>::quiet_NaN();
          }
        }
      });
    }
    for (auto& th : pool) th.join();
    body.reserve(nlat * nlon * 36 + 32);
    body += "lat_deg,lon_deg,height_m\n";
    for (std::size_t i = 0; i < nlat; ++i) {
      for (std::size_t j = 0; j < nlon; ++j) {
        body += Num(lats[i], 9);
        body += ',';
        body += Num(lons[j], 9);
        body += ',';
        body += Num(h[i * nlon + j], 4);
        body += '\n';
      }
    }
  }
  if (a.out.empty()) {
    std::cout << head.str() << body;
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
  } else {
    const std::string tmp = a.out + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      if (!f) throw std::runtime_error("cannot write " + tmp);
      f << head.str() << body;
      f.flush();
      if (!f) throw std::runtime_error("cannot write " + tmp);
    }
    if (std::rename(tmp.c_str(), a.out.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + a.out);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"edl-terrain-sample: heights of a scenario's terrain on a lat/lon grid (CSV), for edl report"};
  app.add_option("scenario", a.scenario, "scenario YAML (a case folder's resolved scenario.yaml)")->required();
  app.add_option("--seed", a.seed, "run seed (default: the scenario's seed, 1 if absent); seeds synthetic terrain")
      ->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max()));
  app.add_flag("--info", a.info, "print the header (model, reference radius, ...) only");
  app.add_option("--lat", a.lat, "latitude range MIN MAX [deg]")->expected(2);
  app.add_option("--lon", a.lon, "east longitude range MIN MAX [deg]")->expected(2);
  app.add_option("--size", a.size, "grid size NLAT NLON")->expected(2);
  app.add_option("--level", a.level,
                 "synthetic terrain: pyramid level; auto = the coarsest resolving the grid spacing (at most the run's), "
                 "run = terrain.synthetic.height_level");
  app.add_option("--out", a.out, "CSV file (default: standard output)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "edl-terrain-sample: " << e.what() << " (--help for usage)\n";
    return 2;
  }
  try {
    return Run(a);
  } catch (const UsageError& e) {
    std::cerr << "edl-terrain-sample: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "edl-terrain-sample: " << e.what() << "\n";
    return 1;
  }
}
