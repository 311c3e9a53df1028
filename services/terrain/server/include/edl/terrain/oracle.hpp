// The Oracle of the instrument terrain server: from the body state and the
// instruments' pointing it predicts the footprints each instrument will need
// over a look-ahead horizon and turns them into prioritised patch needs; the
// PatchScheduler sequences generation, transport and upload of those patches
// under a per-step generation budget and an upload latency, keeps a cache of
// resident tiles, always keeps a backup patch per instrument, and records
// lateness.
//
// Footprint model (DSENDS-style terrain server, Balaram et al., "DSENDS - A
// High-Fidelity Dynamics and Spacecraft Simulator for Entry, Descent and
// Surface Landing", IEEE Aerospace 2002, sec. on terrain): the boresight ray
// from the body position propagated over the horizon, along the motion of the
// body's nominal trajectory from its current state when the scenario gives
// one (nominal.hpp), else with its current planet-relative velocity and
// attitude, p(tau) = p_PB_P + v_PB_P tau, is intersected with the sphere of radius
// R + surface_height (or stopped at max_range); the needed ground spacing is
// range * angular_resolution; the footprint radius is
// range * tan(footprint_half_angle) + margin + relief * tan(off-vertical angle)
// + margin_fraction * |v_ground| tau (the prediction's own uncertainty).
//
// A footprint too big (more than max_tiles_per_footprint tiles) or moving
// too fast over the ground (more than a tile within the latency) is not
// staged: the backup serves it.
//
// Backup: one window per instrument centred below the body, at the finest
// level whose backup_size cells span the disc every ray of the field of
// regard can reach from the current altitude,
// r = min((h + relief) tan(g), max_range sin(g)) + margin + |v| latency,
// g = off-vertical angle of the boresight + field-of-regard half-angle; the
// window is sized for 1.5 (r + |v| (latency + backup_hold)) so that it lasts.
//
// Pointing is given in the local north-east-down frame L at the body
// (3-DOF bodies carry no attitude; with 6-DOF bodies it becomes frame B).
//
// Everything here runs on simulated time and step counts: in lockstep the
// patches a query sees do not depend on wall-clock timing. Wall-clock
// generation and transport times are measured by the caller and kept as
// running averages for the report.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "edl/math.hpp"
#include "edl/terrain/nominal.hpp"
#include "edl/terrain/patch.hpp"
#include "edl/terrain/patch_buffer.hpp"

namespace edl::terrain {

struct InstrumentPointing {
  std::string name;
  std::uint32_t body_id{0};
  Vec3 boresight_L{0.0, 0.0, 1.0};     // [-] unit boresight, local NED (default nadir); used unless body_frame
  bool body_frame{false};              // true: the boresight is boresight_B, fixed in the body axes
  Vec3 boresight_B{1.0, 0.0, 0.0};     // [-] unit boresight, body frame B (with body_frame)
  double field_of_regard{30.0 * kDegToRad};  // [rad] half-angle the instrument may look around the boresight
  double footprint_half_angle{3.0 * kDegToRad};  // [rad] half-angle of the beam it samples
  double angular_resolution{1e-3};     // [rad] needed ground spacing = range * this
  double max_range{20000.0};           // [m]
};

struct BodyKinematics {
  std::uint32_t body_id{0};
  Vec3 p_PB_P{Vec3::Zero()};  // [m]
  Vec3 v_PB_P{Vec3::Zero()};  // [m/s]
  Quat q_PB{Quat::Identity()};  // attitude B to P (the Oracle holds it over the horizon)
};

// The unit boresight in P of `pointing` on `body`, R_PL the local NED at the
// point the ray starts from: R_PB boresight_B, or R_PL boresight_L.
Vec3 BoresightP(const InstrumentPointing& pointing, const BodyKinematics& body, const Mat3& R_PL);

struct OracleConfig {
  PyramidConfig pyramid;
  double reference_radius{3389.5e3};  // [m]
  double surface_height{0.0};         // [m] nominal terrain height for the intersection
  double relief{100.0};               // [m] bound on |terrain - surface_height| near the site
  double horizon{2.0};                // [s] look-ahead; 0 = no prediction (current footprint only)
  int samples{21};                    // >= 1 footprint predictions over [0, horizon]
  std::int32_t tile_size{64};         // [cells] tiles are (tile_size + 1)^2 samples
  std::int32_t backup_size{256};      // [cells] backup windows are (backup_size + 1)^2 samples
  double margin{5.0};                 // [m] added to every footprint radius
  double margin_fraction{0.05};       // [-] radius growth per metre of predicted travel
  double latency{0.1};                // [s] simulated time from scheduling to availability
  // A footprint is not staged (the backup serves it) when it needs more
  // tiles than this, or when its ground track crosses more than a tile
  // within the latency: a cost guard for hypersonic flight, when the
  // altimeter cannot see the ground anyway.
  int max_tiles_per_footprint{36};
  double backup_hold{2.0};            // [s] a backup is sized to last this long at the current speed
  // Nominal trajectories by body id: the look-ahead of those bodies follows
  // them (nominal.hpp); the others fly straight.
  std::map<std::uint32_t, std::shared_ptr<const NominalTrajectory>> nominal;
};

// Throws std::invalid_argument naming the field.
void Validate(const OracleConfig& c);
void Validate(const InstrumentPointing& p);

struct Footprint {
  double t{0.0};        // [s] time of the prediction
  double lat{0.0};      // [rad] where the boresight meets the surface (or ends at max_range)
  double lon{0.0};      // [rad]
  double range{0.0};    // [m] along the boresight, <= max_range
  double radius{0.0};   // [m] ground radius to cover
  int level{0};         // level of the needed resolution
  bool on_ground{false};  // false: the ray ends at max_range above the surface
  bool stageable{true};   // false: too large or too fast to stage (see OracleConfig)
};

struct Need {
  PatchKey key;
  double need_time{0.0};  // [s] earliest predicted use
  std::uint32_t instrument{0};
};

class Oracle {
 public:
  explicit Oracle(OracleConfig config);
  const OracleConfig& config() const { return config_; }

  // The body's predicted kinematics at t + tau from its state at t: along its
  // nominal trajectory's motion if it has one, else straight, attitude held.
  BodyKinematics Propagate(double t, double tau, const BodyKinematics& body) const;
  // The footprint of the boresight of `pointing` from `body` at time t + tau.
  Footprint FootprintAt(double t, double tau, const BodyKinematics& body, const InstrumentPointing& pointing) const;
  // config.samples footprints over [t, t + horizon].
  std::vector<Footprint> Predict(double t, const BodyKinematics& body, const InstrumentPointing& pointing) const;
  // Tiles covering the predicted footprints, each once with its earliest need
  // time; sorted by need time, then level, then row, then column.
  std::vector<Need> Needs(double t, const BodyKinematics& body, const InstrumentPointing& pointing,
                          std::uint32_t instrument) const;
  // Ground radius the backup must cover around the body's nadir, and the
  // backup window for it (the finest level that fits).
  double BackupRadius(const BodyKinematics& body, const InstrumentPointing& pointing) const;
  PatchKey BackupWindow(const BodyKinematics& body, const InstrumentPointing& pointing) const;
  // True if `resident` (a backup window, rows == 0 if none) covers the backup
  // disc now and `latency` later, and no backup two levels finer would fit.
  bool BackupCovers(const PatchKey& resident, const BodyKinematics& body, const InstrumentPointing& pointing) const;
  // The nadir latitude/longitude of a body.
  static void Nadir(const BodyKinematics& body, double& lat, double& lon);

 private:
  OracleConfig config_;
};

struct SchedulerConfig {
  std::uint32_t tile_slots{48};         // slots for tiles (backups have their own)
  std::uint64_t budget_px_per_step{40000};  // samples generated per step at most (backups exempt)
  std::uint64_t latency_steps{10};      // steps from scheduling to upload
};

// What to do this step.
struct Upload {
  PatchKey key;
  SlotRole role{SlotRole::kTile};
  std::uint32_t instrument{0};
  std::uint32_t slot{0};  // buffer slot to write (backups: slot = instrument)
};

struct SchedulerStats {
  std::uint64_t tiles_scheduled{0};
  std::uint64_t tiles_uploaded{0};
  std::uint64_t backups_uploaded{0};
  std::uint64_t late_uploads{0};
  double worst_lateness{0.0};   // [s] over uploaded tiles and tiles still in flight past their need
  std::uint64_t deferred{0};    // need-steps left unscheduled by the budget
  std::uint64_t evictions{0};
  std::uint64_t dropped{0};     // uploads with no slot to go to
};

// Deterministic sequencing: what is generated (scheduled) at step k becomes
// available (is written to the buffers) at step k + latency_steps. Step 0 is
// pre-staging (what the server stages before the run starts): what it
// schedules is uploaded at once and is not limited by the budget.
// Slots 0..instruments-1 hold the backups, the rest tiles.
class PatchScheduler {
 public:
  PatchScheduler(SchedulerConfig config, std::uint32_t instruments);

  struct StepPlan {
    std::vector<PatchKey> generate;  // generate now (goes in flight)
    std::vector<Upload> upload;      // write to the buffers now (previously generated)
  };
  // needs: the tiles every instrument needs (any order, duplicates allowed);
  // backups: the backup window each instrument needs now (index = instrument),
  // and whether the resident one still covers (then it is kept).
  StepPlan Step(std::uint64_t k, double t, double dt, const std::vector<Need>& needs,
                const std::vector<PatchKey>& backups, const std::vector<bool>& backup_ok);

  std::uint32_t slot_count() const { return instruments_ + config_.tile_slots; }
  // Changes the upload latency from the next scheduling on.
  void set_latency_steps(std::uint64_t steps) { config_.latency_steps = steps; }
  std::uint64_t latency_steps() const { return config_.latency_steps; }
  const SchedulerStats& stats() const { return stats_; }
  // The key resident in a slot (rows == 0 if empty).
  const PatchKey& Resident(std::uint32_t slot) const { return slots_.at(slot).key; }

 private:
  struct SlotState {
    PatchKey key;
    double last_need{-1e300};
  };
  struct InFlight {
    PatchKey key;
    SlotRole role;
    std::uint32_t instrument;
    std::uint64_t ready_step;
    double earliest_need;
  };
  static std::tuple<int, std::int64_t, std::int64_t, std::int32_t, std::int32_t> Tuple(const PatchKey& k) {
    return {k.level, k.row0, k.col0, k.rows, k.cols};
  }

  SchedulerConfig config_;
  std::uint32_t instruments_;
  std::vector<SlotState> slots_;
  std::deque<InFlight> in_flight_;
  std::vector<bool> backup_in_flight_;
  SchedulerStats stats_;
};

}  // namespace edl::terrain
