#include "terrain_node.hpp"

#include "edl/rng.hpp"
#include "edl/terrain/esri_ascii_dem.hpp"
#include "edl/terrain/generator_source.hpp"
#include "edl/terrain/patch_message.hpp"
#include "edl/terrain/plane_terrain.hpp"
#include "edl/terrain/reference_surface.hpp"
#include "edl/terrain/sampled_generator.hpp"
#include "edl/terrain/sphere_terrain.hpp"
#include "edl/terrain/synthetic_terrain.hpp"

namespace edl::terrain {

namespace {

// `terrain.synthetic`: the main CompositeConfig parameters (README,
// "Terrain models"). The seed is DeriveSeed(run seed + seed_offset, "terrain").
CompositeConfig ParseSynthetic(const config::Node& t, std::uint64_t run_seed, double radius,
                               const PyramidConfig& pyramid, int* height_level) {
  CompositeConfig c;
  c.common.radius = radius;
  c.common.pyramid = pyramid;
  const config::Node s = t.Child("synthetic");
  const auto offset = static_cast<std::uint64_t>(s.Integer("seed_offset", 0, 0, std::int64_t{1} << 62));
  c.common.seed = DeriveSeed(run_seed + offset, "terrain");
  c.fractal.sigma0 = s.Number("fractal_sigma_m", c.fractal.sigma0, config::kNonNegative);
  c.fractal.hurst = s.Number("hurst", c.fractal.hurst, {1e-3, 1.0});
  c.fractal.coarsest_level =
      static_cast<int>(s.Integer("fractal_coarsest_level", c.fractal.coarsest_level, -20, pyramid.max_level));
  c.craters = s.Bool("craters", c.craters);
  c.crater.n_ref = s.Number("crater_density_per_km2", c.crater.n_ref * 1e6, config::kNonNegative) * 1e-6;
  c.crater.d_ref = s.Number("crater_d_ref_m", c.crater.d_ref, config::kPositive);
  c.crater.slope = s.Number("crater_slope", c.crater.slope, {0.1, 6.0});
  c.crater.d_min = s.Number("crater_d_min_m", c.crater.d_min, config::kPositive);
  c.crater.d_max = s.Number("crater_d_max_m", c.crater.d_max, config::kPositive);
  c.rocks = s.Bool("rocks", c.rocks);
  c.rock.k = s.Number("rock_k", c.rock.k, {0.0, 0.9});
  c.rock.d_min = s.Number("rock_d_min_m", c.rock.d_min, config::kPositive);
  c.rock.d_max = s.Number("rock_d_max_m", c.rock.d_max, config::kPositive);
  *height_level = static_cast<int>(s.Integer("height_level", pyramid.max_level, 0, pyramid.max_level));
  s.Finish();
  return c;
}

}  // namespace

TerrainServiceConfig ParseTerrainConfig(const config::Node& root, std::uint64_t run_seed) {
  TerrainServiceConfig cfg;
  cfg.planet = ParsePlanet(root);
  cfg.body_count = ListBodies(root).size();
  cfg.stack = std::make_shared<TerrainStack>();
  const config::Node t = root.Child("terrain");
  const std::string model = t.OneOf("model", {"sphere", "plane", "dem", "reference", "synthetic"});
  cfg.server = ParseTerrainServer(root, ToSeconds(ParseTime(root).dt));
  const double R = cfg.planet.reference_radius;
  // Height of the surface above the reference sphere: `height_m`, or a
  // surface radius `radius_km` (e.g. the landing-site radius).
  auto height_of = [&](const config::Node& n, double fallback) {
    if (n.Has("height_m") && n.Has("radius_km")) n.Fail("give at most one of height_m or radius_km");
    if (n.Has("radius_km")) return n.Number("radius_km", config::kPositive) * 1e3 - R;
    return n.Number("height_m", fallback, {-5e4, 5e4});
  };
  try {
    if (model == "reference") {
      // The planet's reference surface itself (sphere or ellipsoid): height 0.
      cfg.nominal_height = 0.0;
      cfg.stack->Add(std::make_shared<SphereTerrain>(SphereTerrainConfig{0.0}));
    } else if (model == "sphere") {
      cfg.nominal_height = height_of(t, 0.0);
      cfg.stack->Add(std::make_shared<SphereTerrain>(SphereTerrainConfig{cfg.nominal_height}));
    } else if (model == "synthetic") {
      // Fractal base + power-law craters + Golombek rocks on a sphere
      // `height_m` (or `radius_km`) above the reference: one generator for the
      // server's patches and (at height_level) the height below each body.
      const PyramidConfig pyramid = cfg.server ? cfg.server->oracle.pyramid : PyramidConfig{};
      int level = pyramid.max_level;
      const CompositeConfig cc = ParseSynthetic(t, run_seed, R, pyramid, &level);
      cfg.nominal_height = height_of(t, 0.0);
      auto base = std::make_shared<SourceReference>(
          std::make_shared<SphereTerrain>(SphereTerrainConfig{cfg.nominal_height}));
      cfg.generator = std::make_shared<CompositeTerrain>(cc, nullptr, base);
      cfg.stack->Add(std::make_shared<GeneratorTerrainSource>(cfg.generator, level, R, "synthetic"));
    } else if (model == "plane") {
      PlaneTerrainConfig pc;
      pc.reference_radius = R;
      pc.site_lat = t.Number("site_lat_deg", {-90.0, 90.0}) * kDegToRad;
      pc.site_lon = t.Number("site_lon_deg", {-360.0, 360.0}) * kDegToRad;
      pc.height = height_of(t, 0.0);
      cfg.nominal_height = pc.height;
      cfg.stack->Add(std::make_shared<PlaneTerrain>(pc));
    } else {
      const std::string file = t.File("file");
      try {
        cfg.stack->Add(std::make_shared<EsriAsciiDem>(EsriAsciiDemConfig{file, R}));
      } catch (const std::runtime_error& e) {
        t.FailKey("file", e.what());
      }
      // Outside the DEM the surface falls back to a sphere.
      cfg.nominal_height = t.Number("fallback_height_m", 0.0, {-5e4, 5e4});
      cfg.stack->Add(std::make_shared<SphereTerrain>(SphereTerrainConfig{cfg.nominal_height}));
    }
  } catch (const std::invalid_argument& e) {
    t.Fail(e.what());
  }
  t.Claim("server");
  t.Finish();
  if (cfg.server) {
    ParseNominal(root, cfg.server->oracle);
    cfg.server->oracle.reference_radius = R;
    cfg.server->oracle.surface_height = cfg.nominal_height;
    // The pointing of every altimeter (the instruments' parser validates the
    // rest of each entry).
    const auto bodies = ListBodies(root);
    if (const auto inst = root.OptionalChild("instruments")) {
      for (const config::Node& a : inst->OptionalSequence("altimeters")) {
        const std::string name = a.String("name");
        const std::string body = a.String("body", bodies.front().name);
        std::uint32_t id = 0;
        for (const auto& b : bodies) id = b.name == body ? b.id : id;
        if (id == 0) a.FailKey("body", "no body named '" + body + "' in vehicle.bodies");
        cfg.pointings.push_back(ParsePointing(a, name, id));
      }
    }
  }
  return cfg;
}

void DdsPatchSink::Write(std::uint32_t slot, const Patch& patch, SlotRole role, std::uint32_t instrument,
                         std::uint64_t uploaded_step) {
  if (uploaded_step != step_) {
    step_ = uploaded_step;
    count_ = 0;
  }
  if (count_ >= static_cast<std::uint32_t>(qos::kPatchDepth)) {
    throw std::runtime_error("terrain server: more than " + std::to_string(qos::kPatchDepth) + " patches uploaded in step " +
                             std::to_string(uploaded_step) +
                             ", more than the DDS patch history holds (edl_patch_writer); lower "
                             "terrain.server.budget_px_per_step or use transport shm");
  }
  msg::TerrainPatch m = PatchMessage(patch, role, instrument, slot, run_id_, uploaded_step, count_);
  writer_.Write(m);
  ++count_;
}

msg::TerrainServerStatus DdsPatchSink::Status(std::uint64_t k) const {
  return StatusMessage(stats_, run_id_, k, step_ == k ? count_ : 0);
}

void TerrainNode::Configure(const config::Node& scenario, std::uint64_t seed) {
  config_ = ParseTerrainConfig(scenario, seed);
  writer_ = MakeWriter<msg::TerrainHeight, msg::TerrainHeightPubSubType>(topics::kTerrainHeight, qos::kStepWriter,
                                                                         SubscriberCount(topics::kTerrainHeight));
  log().info("terrain: {}", config_.stack->Describe());
  if (config_.server) {
    // The synthetic terrain is its own patch generator; the other surfaces
    // are sampled onto the patch grid.
    std::shared_ptr<const PatchGenerator> gen = config_.generator;
    if (!gen) gen = std::make_shared<SampledSourceGenerator>(config_.stack, config_.server->oracle.pyramid);
    if (config_.server->transport == "dds") {
      // Patches as DDS samples to the instruments (which may be on another host).
      patch_writer_ = MakeWriter<msg::TerrainPatch, msg::TerrainPatchPubSubType>(topics::kTerrainPatch, qos::kPatchWriter,
                                                                                 SubscriberCount(topics::kTerrainPatch));
      auto sink = std::make_unique<DdsPatchSink>(*patch_writer_, run_id());
      dds_sink_ = sink.get();
      server_ = std::make_unique<TerrainServer>(*config_.server, gen, config_.pointings, std::move(sink));
    } else {
      server_ = std::make_unique<TerrainServer>(*config_.server, gen, config_.pointings, PatchSegmentName(run_id()));
    }
    log().info("terrain server: transport {}, oracle {}, horizon {} s, latency {} steps, {} instrument(s), {} tile slots, budget {} px/step",
               config_.server->transport, config_.server->use_oracle ? "on" : "off", config_.server->oracle.horizon,
               config_.server->scheduler.latency_steps, config_.pointings.size(), config_.server->scheduler.tile_slots,
               config_.server->scheduler.budget_px_per_step);
  }
}

void TerrainNode::OnStop() {
  if (!server_) return;
  const ServerStats s = server_->Stats();
  const SchedulerStats& q = server_->scheduler_stats();
  log().info("terrain server: {} tiles and {} backups generated ({} px), {} late (worst {:.3f} s), {} deferred by the budget, "
             "{} evictions, {} dropped; generation {:.1f} ns/px, transport {:.2f} ns/px (wall, running means)",
             s.patches_generated, s.backups_generated, s.pixels_generated, s.late_patches, s.worst_lateness, q.deferred,
             q.evictions, q.dropped, s.mean_generation_ns_per_px, s.mean_transport_ns_per_px);
  std::string levels;
  const auto& per = server_->generated_per_level();
  for (std::size_t l = 0; l < per.size(); ++l) {
    if (per[l] > 0) levels += " L" + std::to_string(l) + ":" + std::to_string(per[l]);
  }
  log().info("terrain server: patches generated per level:{}", levels);
}

bool TerrainNode::Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) {
  if (Bodies().size() != config_.body_count) throw std::runtime_error("the tick carries the wrong number of bodies");
  for (const msg::BodyState& s : Bodies()) {
    const TerrainQuery q{s.lat_deg() * kDegToRad, s.lon_deg() * kDegToRad};
    const StackAnswer a = config_.stack->QueryWithSource(q);
    msg::TerrainHeight out;
    out.run_id(run_id());
    out.step(k);
    out.t_ns(t);
    out.body_id(s.body_id());
    out.lat_deg(s.lat_deg());
    out.lon_deg(s.lon_deg());
    out.valid(a.answer.valid);
    out.height(a.answer.valid ? a.answer.height : 0.0);
    out.height_above_terrain(s.alt() - out.height());
    for (int i = 0; i < 3; ++i) out.normal_P()[i] = a.answer.valid ? a.answer.normal_P[i] : 0.0;
    for (int i = 0; i < 4; ++i) out.q_PB()[i] = s.q_PB()[i];
    out.source(a.source_index >= 0 ? config_.stack->source(static_cast<std::size_t>(a.source_index)).Describe() : "none");
    writer_->Write(out);
    Ack().terrain().push_back(out);
  }
  if (server_) {
    // Stage the patches of step k before acknowledging k (the instruments
    // read them after our acknowledgement).
    std::vector<BodyKinematics> bodies;
    for (const msg::BodyState& s : Bodies()) {
      bodies.push_back({s.body_id(), Vec3(s.p_PB_P()[0], s.p_PB_P()[1], s.p_PB_P()[2]),
                        Vec3(s.v_PB_P()[0], s.v_PB_P()[1], s.v_PB_P()[2]),
                        Quat(s.q_PB()[0], s.q_PB()[1], s.q_PB()[2], s.q_PB()[3])});
    }
    server_->Step(k, ToSeconds(t), ToSeconds(dt), bodies);
    // Over DDS the acknowledgement says how many patch samples of step k the
    // instruments must have before they start k.
    if (dds_sink_ != nullptr) Ack().terrain_server().push_back(dds_sink_->Status(k));
    const ServerStats st = server_->Stats();
    if (st.late_patches > logged_late_ && (logged_late_ == 0 || st.late_patches >= 2 * logged_late_)) {
      log().warn("terrain server: {} patch(es) uploaded late so far, worst {:.3f} s", st.late_patches, st.worst_lateness);
      logged_late_ = st.late_patches;
    }
  }
  return false;
}

}  // namespace edl::terrain
