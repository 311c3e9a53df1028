#include "edl/instruments/terrain_view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "edl/terrain/tiling.hpp"

namespace edl::instruments {

const char* ServedName(Served s) {
  switch (s) {
    case Served::kRequested: return "requested";
    case Served::kCoarser: return "coarser";
    case Served::kBackup: return "backup";
    case Served::kUnanswered: return "unanswered";
  }
  return "unknown";
}

TerrainView::TerrainView(terrain::PyramidConfig pyramid, double reference_radius)
    : pyramid_(pyramid), radius_(reference_radius) {
  if (!(radius_ > 0.0) || !std::isfinite(radius_)) throw std::invalid_argument("TerrainView: reference_radius must be > 0");
}

void TerrainView::Set(std::uint32_t slot, ViewPatch patch) {
  if (slot >= slots_.size()) slots_.resize(slot + 1U);
  const auto n = static_cast<std::size_t>(patch.patch.key.rows) * static_cast<std::size_t>(patch.patch.key.cols);
  if (patch.role == terrain::SlotRole::kEmpty || n == 0) {
    Clear(slot);
    return;
  }
  if (patch.patch.height.size() != n) throw std::invalid_argument("TerrainView::Set: heights do not match rows x cols");
  slots_[slot].used = true;
  slots_[slot].p = std::move(patch);
  Reorder();
}

void TerrainView::Clear(std::uint32_t slot) {
  if (slot < slots_.size()) slots_[slot].used = false;
  Reorder();
}

std::size_t TerrainView::patch_count() const { return order_.size(); }

void TerrainView::Reorder() {
  order_.clear();
  for (std::uint32_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].used) order_.push_back(i);
  }
  std::stable_sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return slots_[a].p.patch.key.level > slots_[b].p.patch.key.level;
  });
}

bool TerrainView::Sample(const Entry& e, double lat, double lon, double& h) const {
  const terrain::Patch& p = e.p.patch;
  const double r = terrain::GridRow(lat, p.step) - static_cast<double>(p.key.row0);
  const double c = terrain::GridCol(lon, p.step) - static_cast<double>(p.key.col0);
  if (!(r >= 0.0) || !(c >= 0.0) || r > p.key.rows - 1 || c > p.key.cols - 1) return false;
  auto r0 = static_cast<std::int32_t>(std::floor(r));
  auto c0 = static_cast<std::int32_t>(std::floor(c));
  r0 = std::min(r0, p.key.rows - 2);
  c0 = std::min(c0, p.key.cols - 2);
  const double fr = r - r0, fc = c - c0;
  const double h00 = p.At(r0, c0), h01 = p.At(r0, c0 + 1), h10 = p.At(r0 + 1, c0), h11 = p.At(r0 + 1, c0 + 1);
  h = (1.0 - fr) * ((1.0 - fc) * h00 + fc * h01) + fr * ((1.0 - fc) * h10 + fc * h11);
  return true;
}

HeightAnswer TerrainView::Height(double lat, double lon, int required_level, std::uint32_t instrument) const {
  HeightAnswer a;
  if (!std::isfinite(lat) || !std::isfinite(lon)) return a;
  double h = 0.0;
  // Tiles, finest first.
  for (std::uint32_t i : order_) {
    const Entry& e = slots_[i];
    if (e.p.role != terrain::SlotRole::kTile || e.p.patch.key.rows < 2 || e.p.patch.key.cols < 2) continue;
    if (Sample(e, lat, lon, h)) {
      a.valid = true;
      a.height = h;
      a.level = e.p.patch.key.level;
      a.served = a.level >= required_level ? Served::kRequested : Served::kCoarser;
      a.spacing = e.p.patch.step * radius_;
      return a;
    }
  }
  for (std::uint32_t i : order_) {
    const Entry& e = slots_[i];
    if (e.p.role != terrain::SlotRole::kBackup || e.p.instrument != instrument) continue;
    if (e.p.patch.key.rows < 2 || e.p.patch.key.cols < 2) continue;
    if (Sample(e, lat, lon, h)) {
      a.valid = true;
      a.height = h;
      a.level = e.p.patch.key.level;
      a.served = Served::kBackup;
      a.spacing = e.p.patch.step * radius_;
      return a;
    }
  }
  return a;
}

RayAnswer TerrainView::Ray(const Vec3& origin_P, const Vec3& dir_P, double max_range, double angular_resolution,
                           std::uint32_t instrument) const {
  RayAnswer out;
  if (!origin_P.allFinite() || !dir_P.allFinite() || !(dir_P.norm() > 0.0) || !(max_range > 0.0)) return out;
  const Vec3 d = dir_P.normalized();
  // Height of point s above the terrain below it; the level requested for the
  // lookups is that of the range so far (finest at the start).
  auto above = [&](double s, HeightAnswer& ha) {
    const Spherical sp = ToSpherical(origin_P + s * d);
    const int req = terrain::LevelForResolution(pyramid_, radius_, s * angular_resolution);
    ha = Height(sp.lat, sp.lon, req, instrument);
    ++out.lookups;
    return sp.radius - radius_ - ha.height;
  };
  HeightAnswer ha;
  double s = 0.0;
  double prev_s = 0.0;
  double dz = above(s, ha);
  if (!ha.valid) return out;
  if (dz <= 0.0) {  // starts under the surface: a hit at 0
    out.answered = out.hit = true;
    out.range = 0.0;
    out.p_P = origin_P;
    out.level = ha.level;
    out.served = ha.served;
    return out;
  }
  bool crossed = false;
  for (int it = 0; it < 100000; ++it) {
    const double step = std::max(0.5 * dz, 0.25 * ha.spacing);
    prev_s = s;
    s = std::min(s + step, max_range);
    dz = above(s, ha);
    if (!ha.valid) return out;
    if (dz <= 0.0) {
      crossed = true;
      break;
    }
    if (s >= max_range) break;
  }
  if (!crossed) {
    out.answered = true;
    out.hit = false;
    out.range = max_range;
    out.p_P = origin_P + max_range * d;
    out.level = ha.level;
    // A miss needs the resolution of the full range.
    out.served = ha.served;
    return out;
  }
  double lo = prev_s, hi = s;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    HeightAnswer hm;
    const double z = above(mid, hm);
    if (!hm.valid) return out;
    if (z > 0.0) lo = mid;
    else hi = mid;
  }
  out.range = hi;
  out.p_P = origin_P + hi * d;
  (void)above(hi, ha);
  if (!ha.valid) return out;
  out.answered = true;
  out.hit = true;
  out.level = ha.level;
  out.served = ha.served;
  return out;
}

// ---------------------------------------------------------------------------

BufferedTerrainView::BufferedTerrainView(const std::string& segment, terrain::PyramidConfig pyramid,
                                         double reference_radius)
    : reader_(segment), view_(pyramid, reference_radius), seen_(reader_.slot_count(), 0) {}

int BufferedTerrainView::Refresh() {
  int switched = 0;
  terrain::SlotCopy copy;
  for (std::uint32_t i = 0; i < reader_.slot_count(); ++i) {
    if (reader_.Sequence(i) == seen_[i]) continue;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      if (reader_.TryRead(i, copy)) {
        seen_[i] = copy.sequence;
        view_.Set(i, ViewPatch{std::move(copy.patch), copy.role, copy.instrument});
        copy = terrain::SlotCopy{};
        ++switched;
        break;
      }
      ++torn_retries_;
    }
  }
  switches_ += static_cast<std::uint64_t>(switched);
  return switched;
}

ReceivedTerrainView::ReceivedTerrainView(terrain::PyramidConfig pyramid, double reference_radius)
    : view_(pyramid, reference_radius) {}

void ReceivedTerrainView::Stage(std::uint32_t slot, ViewPatch patch) {
  const terrain::PatchKey& k = patch.patch.key;
  const std::string what = "terrain patch for slot " + std::to_string(slot) + ": ";
  if (k.rows <= 0 || k.cols <= 0)
    throw std::invalid_argument(what + "rows and cols must be positive (got " + std::to_string(k.rows) + " x " +
                                std::to_string(k.cols) + ")");
  if (patch.patch.height.size() != static_cast<std::size_t>(k.rows) * static_cast<std::size_t>(k.cols))
    throw std::invalid_argument(what + std::to_string(patch.patch.height.size()) + " heights for " +
                                std::to_string(k.rows) + " x " + std::to_string(k.cols) + " samples");
  if (k.level < 0 || k.level > view_.pyramid().max_level)
    throw std::invalid_argument(what + "level " + std::to_string(k.level) + " outside the pyramid (0.." +
                                std::to_string(view_.pyramid().max_level) + ")");
  const double step = terrain::LevelStep(view_.pyramid(), k.level);
  if (!(std::abs(patch.patch.step - step) <= 1e-12 * step))
    throw std::invalid_argument(what + "grid step " + std::to_string(patch.patch.step) + " rad is not level " +
                                std::to_string(k.level) + "'s");
  if (patch.role != terrain::SlotRole::kTile && patch.role != terrain::SlotRole::kBackup)
    throw std::invalid_argument(what + "role " + std::to_string(static_cast<int>(patch.role)) + " is neither tile (1) nor backup (2)");
  for (const float h : patch.patch.height) {
    if (!std::isfinite(h)) throw std::invalid_argument(what + "a height is not finite");
  }
  pending_[slot] = std::move(patch);
}

int ReceivedTerrainView::Refresh() {
  const int switched = static_cast<int>(pending_.size());
  for (auto& [slot, p] : pending_) view_.Set(slot, std::move(p));
  pending_.clear();
  switches_ += static_cast<std::uint64_t>(switched);
  return switched;
}

}  // namespace edl::instruments
