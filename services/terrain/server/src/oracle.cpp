#include "edl/terrain/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "edl/terrain/tiling.hpp"

namespace edl::terrain {

namespace {
bool Finite(double x) { return std::isfinite(x); }
// Backups are sized for this much more than the disc they must cover, so one
// lasts while the body moves.
constexpr double kBackupSlack = 1.5;
}  // namespace

void Validate(const OracleConfig& c) {
  if (!(c.pyramid.base_step > 0.0) || !Finite(c.pyramid.base_step)) throw std::invalid_argument("oracle: pyramid.base_step must be > 0");
  if (c.pyramid.max_level < 0 || c.pyramid.max_level > 30) throw std::invalid_argument("oracle: pyramid.max_level must be in [0, 30]");
  if (!(c.reference_radius > 0.0) || !Finite(c.reference_radius)) throw std::invalid_argument("oracle: reference_radius must be > 0");
  if (!Finite(c.surface_height)) throw std::invalid_argument("oracle: surface_height must be finite");
  if (!(c.relief >= 0.0) || !Finite(c.relief)) throw std::invalid_argument("oracle: relief must be >= 0");
  if (!(c.horizon >= 0.0) || !Finite(c.horizon)) throw std::invalid_argument("oracle: horizon must be >= 0");
  if (c.samples < 1 || c.samples > 1000) throw std::invalid_argument("oracle: samples must be in [1, 1000]");
  if (c.tile_size < 2 || c.tile_size > 4096) throw std::invalid_argument("oracle: tile_size must be in [2, 4096]");
  if (c.backup_size < 2 || c.backup_size > 4096) throw std::invalid_argument("oracle: backup_size must be in [2, 4096]");
  if (!(c.margin >= 0.0) || !Finite(c.margin)) throw std::invalid_argument("oracle: margin must be >= 0");
  if (!(c.margin_fraction >= 0.0) || !Finite(c.margin_fraction)) throw std::invalid_argument("oracle: margin_fraction must be >= 0");
  if (!(c.latency >= 0.0) || !Finite(c.latency)) throw std::invalid_argument("oracle: latency must be >= 0");
  if (!(c.backup_hold >= 0.0) || !Finite(c.backup_hold)) throw std::invalid_argument("oracle: backup_hold must be >= 0");
  if (c.max_tiles_per_footprint < 1) throw std::invalid_argument("oracle: max_tiles_per_footprint must be >= 1");
}

void Validate(const InstrumentPointing& p) {
  const std::string n = "instrument '" + p.name + "': ";
  if (!p.boresight_L.allFinite() || !(p.boresight_L.norm() > 0.0)) throw std::invalid_argument(n + "boresight must be a non-zero vector");
  if (!p.boresight_B.allFinite() || !(p.boresight_B.norm() > 0.0)) throw std::invalid_argument(n + "boresight_B must be a non-zero vector");
  if (!(p.field_of_regard >= 0.0 && p.field_of_regard < 0.5 * kPi)) throw std::invalid_argument(n + "field_of_regard must be in [0, 90) deg");
  if (!(p.footprint_half_angle >= 0.0 && p.footprint_half_angle < 0.5 * kPi)) throw std::invalid_argument(n + "footprint_half_angle must be in [0, 90) deg");
  if (!(p.angular_resolution > 0.0) || !Finite(p.angular_resolution)) throw std::invalid_argument(n + "angular_resolution must be > 0");
  if (!(p.max_range > 0.0) || !Finite(p.max_range)) throw std::invalid_argument(n + "max_range must be > 0");
}

Oracle::Oracle(OracleConfig config) : config_(config) { Validate(config_); }

void Oracle::Nadir(const BodyKinematics& body, double& lat, double& lon) {
  const Spherical s = ToSpherical(body.p_PB_P);
  lat = s.lat;
  lon = s.lon;
}

Vec3 BoresightP(const InstrumentPointing& pointing, const BodyKinematics& body, const Mat3& R_PL) {
  if (pointing.body_frame) return (body.q_PB.normalized() * pointing.boresight_B).normalized();
  return (R_PL * pointing.boresight_L).normalized();
}

BodyKinematics Oracle::Propagate(double t, double tau, const BodyKinematics& body) const {
  BodyKinematics out = body;
  const auto it = config_.nominal.find(body.body_id);
  if (it == config_.nominal.end()) {
    out.p_PB_P = body.p_PB_P + body.v_PB_P * tau;
    return out;
  }
  const NominalSample a = it->second->At(t), b = it->second->At(t + tau);
  out.p_PB_P = body.p_PB_P + (b.p_PB_P - a.p_PB_P);
  out.v_PB_P = body.v_PB_P + (b.v_PB_P - a.v_PB_P);
  out.q_PB = (b.q_PB * a.q_PB.conjugate() * body.q_PB).normalized();
  return out;
}

Footprint Oracle::FootprintAt(double t, double tau, const BodyKinematics& now, const InstrumentPointing& pointing) const {
  Footprint f;
  f.t = t + tau;
  const BodyKinematics body = Propagate(t, tau, now);
  const Vec3 o = body.p_PB_P;
  const Spherical s = ToSpherical(o);
  const Mat3 R_PL = RotationPL(s.lat, s.lon);
  const Vec3 d = BoresightP(pointing, body, R_PL);
  const Vec3 down = R_PL.col(2);
  const double cos_off = std::clamp(d.dot(down), -1.0, 1.0);
  const double Rs = config_.reference_radius + config_.surface_height;
  // |o + s d|^2 = Rs^2, nearest positive root.
  const double b = o.dot(d);
  const double c = o.squaredNorm() - Rs * Rs;
  const double disc = b * b - c;
  double range = pointing.max_range;
  f.on_ground = false;
  if (disc >= 0.0) {
    const double s_hit = -b - std::sqrt(disc);
    if (s_hit >= 0.0 && s_hit <= pointing.max_range) {
      range = s_hit;
      f.on_ground = true;
    }
  }
  const Spherical e = ToSpherical(o + range * d);
  f.lat = e.lat;
  f.lon = e.lon;
  f.range = range;
  const double off = std::acos(cos_off);
  const double tan_off = off < 0.5 * kPi - 1e-3 ? std::tan(off) : std::tan(0.5 * kPi - 1e-3);
  const Vec3 up = -down;
  const Vec3 v_ground = body.v_PB_P - body.v_PB_P.dot(up) * up;
  f.radius = range * std::tan(pointing.footprint_half_angle) + config_.margin + config_.relief * tan_off +
             config_.margin_fraction * v_ground.norm() * tau;
  // Relief can bring the surface closer than the nominal intersection: ask for
  // the resolution of the nearest it can be.
  const double nearest = std::max(range - config_.relief, 0.0);
  f.level = LevelForResolution(config_.pyramid, config_.reference_radius, nearest * pointing.angular_resolution);
  const double tile_extent = config_.tile_size * LevelStep(config_.pyramid, f.level) * config_.reference_radius;
  f.stageable = v_ground.norm() * config_.latency <= tile_extent;
  return f;
}

std::vector<Footprint> Oracle::Predict(double t, const BodyKinematics& body, const InstrumentPointing& pointing) const {
  std::vector<Footprint> out;
  const int n = config_.horizon > 0.0 ? config_.samples : 1;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double tau = n > 1 ? config_.horizon * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
    out.push_back(FootprintAt(t, tau, body, pointing));
  }
  return out;
}

std::vector<Need> Oracle::Needs(double t, const BodyKinematics& body, const InstrumentPointing& pointing,
                                std::uint32_t instrument) const {
  std::map<std::tuple<int, std::int64_t, std::int64_t>, Need> by_key;
  for (const Footprint& f : Predict(t, body, pointing)) {
    if (!f.stageable) continue;
    const auto tiles = TilesCovering(config_.pyramid, config_.tile_size, f.level, f.lat, f.lon, f.radius,
                                     config_.reference_radius);
    if (static_cast<int>(tiles.size()) > config_.max_tiles_per_footprint) continue;
    for (const PatchKey& k : tiles) {
      auto [it, inserted] = by_key.try_emplace({k.level, k.row0, k.col0}, Need{k, f.t, instrument});
      if (!inserted) it->second.need_time = std::min(it->second.need_time, f.t);
    }
  }
  std::vector<Need> out;
  out.reserve(by_key.size());
  for (auto& [_, n] : by_key) out.push_back(n);
  std::stable_sort(out.begin(), out.end(), [](const Need& a, const Need& b) {
    if (a.need_time != b.need_time) return a.need_time < b.need_time;
    if (a.key.level != b.key.level) return a.key.level < b.key.level;
    if (a.key.row0 != b.key.row0) return a.key.row0 < b.key.row0;
    return a.key.col0 < b.key.col0;
  });
  return out;
}

double Oracle::BackupRadius(const BodyKinematics& body, const InstrumentPointing& pointing) const {
  const Spherical s = ToSpherical(body.p_PB_P);
  const Mat3 R_PL = RotationPL(s.lat, s.lon);
  const Vec3 d = BoresightP(pointing, body, R_PL);
  const double off = std::acos(std::clamp(d.dot(R_PL.col(2)), -1.0, 1.0));
  const double g = std::min(off + pointing.field_of_regard, 0.5 * kPi - 1e-3);
  const double h = std::max(s.radius - config_.reference_radius - config_.surface_height, 0.0);
  const double reach = std::min((h + config_.relief) * std::tan(g), pointing.max_range * std::sin(g));
  return reach + config_.margin + body.v_PB_P.norm() * config_.latency;
}

PatchKey Oracle::BackupWindow(const BodyKinematics& body, const InstrumentPointing& pointing) const {
  // Centred where the body's nadir will be halfway through the upload latency.
  BodyKinematics ahead = body;
  ahead.p_PB_P = body.p_PB_P + body.v_PB_P * (0.5 * config_.latency);
  double lat = 0.0, lon = 0.0;
  Nadir(ahead, lat, lon);
  const double r = kBackupSlack * (BackupRadius(body, pointing) + body.v_PB_P.norm() * (config_.latency + config_.backup_hold));
  int level = 0;
  for (int l = config_.pyramid.max_level; l >= 0; --l) {
    const PatchKey k = WindowAround(config_.pyramid, config_.backup_size, l, lat, lon);
    if (Contains(config_.pyramid, k, lat, lon, r, config_.reference_radius)) {
      level = l;
      break;
    }
  }
  return WindowAround(config_.pyramid, config_.backup_size, level, lat, lon);
}

bool Oracle::BackupCovers(const PatchKey& resident, const BodyKinematics& body, const InstrumentPointing& pointing) const {
  if (resident.rows == 0) return false;
  const double r = BackupRadius(body, pointing);
  double lat = 0.0, lon = 0.0;
  Nadir(body, lat, lon);
  if (!Contains(config_.pyramid, resident, lat, lon, r, config_.reference_radius)) return false;
  BodyKinematics later = body;
  later.p_PB_P = body.p_PB_P + body.v_PB_P * config_.latency;
  Nadir(later, lat, lon);
  if (!Contains(config_.pyramid, resident, lat, lon, r, config_.reference_radius)) return false;
  return BackupWindow(body, pointing).level < resident.level + 2;
}

// ---------------------------------------------------------------------------

PatchScheduler::PatchScheduler(SchedulerConfig config, std::uint32_t instruments)
    : config_(config), instruments_(instruments) {
  if (config_.tile_slots == 0) throw std::invalid_argument("scheduler: tile_slots must be > 0");
  if (config_.budget_px_per_step == 0) throw std::invalid_argument("scheduler: budget_px_per_step must be > 0");
  slots_.resize(instruments_ + config_.tile_slots);
  backup_in_flight_.assign(instruments_, false);
}

PatchScheduler::StepPlan PatchScheduler::Step(std::uint64_t k, double t, double dt, const std::vector<Need>& needs,
                                              const std::vector<PatchKey>& backups, const std::vector<bool>& backup_ok) {
  if (backups.size() != instruments_ || backup_ok.size() != instruments_)
    throw std::invalid_argument("scheduler: one backup per instrument expected");
  StepPlan plan;
  // Earliest need per key this step.
  std::map<std::tuple<int, std::int64_t, std::int64_t, std::int32_t, std::int32_t>, double> need_time;
  for (const Need& n : needs) {
    auto [it, inserted] = need_time.try_emplace(Tuple(n.key), n.need_time);
    if (!inserted) it->second = std::min(it->second, n.need_time);
  }
  for (std::uint32_t s = instruments_; s < slots_.size(); ++s) {
    if (slots_[s].key.rows != 0 && need_time.count(Tuple(slots_[s].key))) slots_[s].last_need = t;
  }
  for (InFlight& f : in_flight_) {
    if (f.role != SlotRole::kTile) continue;
    auto it = need_time.find(Tuple(f.key));
    if (it != need_time.end()) f.earliest_need = std::min(f.earliest_need, it->second);
  }

  // 1. Schedule: backups first (exempt from the budget), then tiles by need
  //    time while the budget lasts. Step 0 pre-stages: nothing is late yet.
  const std::uint64_t ready = k == 0 ? 0 : k + config_.latency_steps;
  for (std::uint32_t i = 0; i < instruments_; ++i) {
    if (backup_ok[i] || backup_in_flight_[i]) continue;
    const bool none_resident = slots_[i].key.rows == 0;
    in_flight_.push_back({backups[i], SlotRole::kBackup, i, none_resident ? k : ready, t});
    backup_in_flight_[i] = true;
    plan.generate.push_back(backups[i]);
  }
  std::set<std::tuple<int, std::int64_t, std::int64_t, std::int32_t, std::int32_t>> known;
  for (std::uint32_t s = instruments_; s < slots_.size(); ++s) {
    if (slots_[s].key.rows != 0) known.insert(Tuple(slots_[s].key));
  }
  for (const InFlight& f : in_flight_) {
    if (f.role == SlotRole::kTile) known.insert(Tuple(f.key));
  }
  std::vector<Need> sorted = needs;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Need& a, const Need& b) {
    if (a.need_time != b.need_time) return a.need_time < b.need_time;
    return a.key.level < b.key.level;
  });
  // Pre-staging before the first step is not limited by the budget.
  std::uint64_t budget = k == 0 ? std::numeric_limits<std::uint64_t>::max() : config_.budget_px_per_step;
  for (const Need& n : sorted) {
    if (known.count(Tuple(n.key))) continue;
    const std::uint64_t px = static_cast<std::uint64_t>(n.key.rows) * static_cast<std::uint64_t>(n.key.cols);
    // Never more in flight than there are tile slots.
    std::size_t tiles_in_flight = 0;
    for (const InFlight& f : in_flight_) tiles_in_flight += f.role == SlotRole::kTile ? 1U : 0U;
    if (px > budget || tiles_in_flight >= config_.tile_slots) {
      ++stats_.deferred;
      continue;
    }
    budget -= px;
    known.insert(Tuple(n.key));
    in_flight_.push_back({n.key, SlotRole::kTile, n.instrument, ready, need_time.at(Tuple(n.key))});
    plan.generate.push_back(n.key);
    ++stats_.tiles_scheduled;
  }

  // 2. Upload what is ready, in scheduling order.
  std::deque<InFlight> waiting;
  for (InFlight& f : in_flight_) {
    if (f.ready_step > k) {
      waiting.push_back(f);
      continue;
    }
    if (f.role == SlotRole::kBackup) {
      slots_[f.instrument].key = f.key;
      backup_in_flight_[f.instrument] = false;
      plan.upload.push_back({f.key, SlotRole::kBackup, f.instrument, f.instrument});
      ++stats_.backups_uploaded;
      continue;
    }
    // A tile: a free slot, else the least recently needed one that is not
    // needed now, else the one whose need lies furthest ahead beyond ours.
    std::uint32_t best = 0;
    bool found = false;
    for (std::uint32_t s = instruments_; s < slots_.size() && !found; ++s) {
      if (slots_[s].key.rows == 0) {
        best = s;
        found = true;
      }
    }
    if (!found) {
      double oldest = std::numeric_limits<double>::infinity();
      for (std::uint32_t s = instruments_; s < slots_.size(); ++s) {
        if (need_time.count(Tuple(slots_[s].key))) continue;
        if (slots_[s].last_need < oldest) {
          oldest = slots_[s].last_need;
          best = s;
          found = true;
        }
      }
    }
    if (!found) {
      double latest = f.earliest_need;
      for (std::uint32_t s = instruments_; s < slots_.size(); ++s) {
        const double nt = need_time.at(Tuple(slots_[s].key));
        if (nt > latest) {
          latest = nt;
          best = s;
          found = true;
        }
      }
    }
    if (!found) {
      ++stats_.dropped;
      continue;
    }
    if (slots_[best].key.rows != 0) ++stats_.evictions;
    slots_[best].key = f.key;
    slots_[best].last_need = t;
    plan.upload.push_back({f.key, SlotRole::kTile, f.instrument, best});
    ++stats_.tiles_uploaded;
    // Late if a step time in [earliest need, now) went without it (a need
    // between two steps is first queried at the later one).
    const double late = t - f.earliest_need;
    if (late >= dt * (1.0 - 1e-6)) {
      ++stats_.late_uploads;
      stats_.worst_lateness = std::max(stats_.worst_lateness, late);
    }
  }
  in_flight_ = std::move(waiting);
  // A tile still in flight past its need is late already: its lateness so
  // far counts toward the worst.
  for (const InFlight& f : in_flight_) {
    const double late = t - f.earliest_need;
    if (f.role == SlotRole::kTile && late >= dt * (1.0 - 1e-6)) stats_.worst_lateness = std::max(stats_.worst_lateness, late);
  }
  return plan;
}

}  // namespace edl::terrain
