#include "edl/terrain/synthetic_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "edl/rng.hpp"

namespace edl::terrain {
namespace {

constexpr double kHalfPi = kPi / 2.0;
constexpr std::uint64_t kRowMul = 0xD6E8FEB86659FD93ull;
constexpr std::uint64_t kColMul = 0x9E3779B97F4A7C15ull;
constexpr int kMaxPoisson = 64;

[[noreturn]] void Bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

void RequireFinitePositive(double v, const std::string& where, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) Bad(where, std::string(field) + " must be finite and > 0");
}

void CheckCommon(const SynthCommon& c, const std::string& where) {
  RequireFinitePositive(c.radius, where, "radius");
  RequireFinitePositive(c.pyramid.base_step, where, "pyramid.base_step");
  if (c.pyramid.max_level < 0 || c.pyramid.max_level > 30) Bad(where, "pyramid.max_level must be in [0, 30]");
}

// Hash of one lattice node: row part precomputed per row.
inline std::uint64_t RowHash(std::uint64_t level_seed, std::int64_t i) {
  return SplitMix64(level_seed ^ (static_cast<std::uint64_t>(i) * kRowMul));
}
inline std::uint64_t NodeHash(std::uint64_t row_hash, std::int64_t j) {
  std::uint64_t z = row_hash + static_cast<std::uint64_t>(j) * kColMul;
  z = (z ^ (z >> 32)) * 0xD6E8FEB86659FD93ull;
  z = (z ^ (z >> 32)) * 0xD6E8FEB86659FD93ull;
  return z ^ (z >> 32);
}
// Uniform in [-1, 1).
inline float Signed(std::uint64_t h) {
  return static_cast<float>(static_cast<std::int32_t>(static_cast<std::uint32_t>(h >> 32))) *
         (1.0f / 2147483648.0f);
}
// Uniform in [0, 1).
inline double Unit(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

std::uint64_t LevelSeed(std::uint64_t seed, int level) {
  return SplitMix64(seed ^ SplitMix64(static_cast<std::uint64_t>(static_cast<std::int64_t>(level)) + 0x51ED2701ull));
}

// A window of one level of a recursion.
struct Grid {
  std::int64_t row0{0}, col0{0};
  std::int32_t rows{0}, cols{0};
  std::vector<float> v;
  float* Row(std::int32_t r) { return v.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(cols); }
  const float* Row(std::int32_t r) const {
    return v.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(cols);
  }
};

enum class Noise { kNone, kFree, kPaired };

// Parent window (level - 1) needed to refine a window.
void ParentWindow(std::int64_t row0, std::int32_t rows, std::int64_t& prow0, std::int32_t& prows) {
  prow0 = row0 >> 1;
  prows = static_cast<std::int32_t>(((row0 + rows) >> 1) - prow0 + 1);
}

// One midpoint-displacement step: bilinear midpoints of the parent plus a
// displacement amp * U[-1, 1) on the samples that are new at this level.
// Every output sample is the same expression of the same parent samples and
// the same hash, whatever the window: bit-exact across windows.
void Refine(const Grid& parent, std::int64_t row0, std::int64_t col0, std::int32_t rows, std::int32_t cols,
            std::uint64_t level_seed, float amp, Noise noise, Grid& g) {
  g.row0 = row0;
  g.col0 = col0;
  g.rows = rows;
  g.cols = cols;
  g.v.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  const std::int64_t pc0 = parent.col0;
  for (std::int32_t r = 0; r < rows; ++r) {
    const std::int64_t i = row0 + r;
    const auto pr = static_cast<std::int32_t>((i >> 1) - parent.row0);
    const float* p0 = parent.Row(pr);
    float* out = g.Row(r);
    const bool odd_row = (i & 1) != 0;
    if (noise == Noise::kFree) {
      const std::uint64_t rh = RowHash(level_seed, i);
      if (!odd_row) {
        for (std::int32_t c = 0; c < cols; ++c) {
          const std::int64_t j = col0 + c;
          const auto pj = static_cast<std::size_t>((j >> 1) - pc0);
          if ((j & 1) == 0) {
            out[c] = p0[pj];
          } else {
            out[c] = 0.5f * (p0[pj] + p0[pj + 1]) + amp * Signed(NodeHash(rh, j));
          }
        }
      } else {
        const float* p1 = p0 + parent.cols;
        for (std::int32_t c = 0; c < cols; ++c) {
          const std::int64_t j = col0 + c;
          const auto pj = static_cast<std::size_t>((j >> 1) - pc0);
          const float n = amp * Signed(NodeHash(rh, j));
          if ((j & 1) == 0) {
            out[c] = 0.5f * (p0[pj] + p1[pj]) + n;
          } else {
            out[c] = 0.25f * ((p0[pj] + p0[pj + 1]) + (p1[pj] + p1[pj + 1])) + n;
          }
        }
      }
    } else {
      // kNone or kPaired. Paired: a new sample (i, j) with i odd is paired
      // with (i ^ 2, j), one with i even (so j odd) with (i, j ^ 2); the
      // pair shares one hash and has opposite signs.
      const bool paired = noise == Noise::kPaired;
      const std::uint64_t rh_own = paired ? RowHash(level_seed, odd_row ? (i & ~std::int64_t{2}) : i) : 0;
      const float row_sign = (i & 2) != 0 ? -1.0f : 1.0f;
      const float* p1 = odd_row ? p0 + parent.cols : p0;
      for (std::int32_t c = 0; c < cols; ++c) {
        const std::int64_t j = col0 + c;
        const auto pj = static_cast<std::size_t>((j >> 1) - pc0);
        const bool odd_col = (j & 1) != 0;
        float base;
        if (!odd_row && !odd_col) {
          out[c] = p0[pj];
          continue;
        }
        if (!odd_row) {
          base = 0.5f * (p0[pj] + p0[pj + 1]);
        } else if (!odd_col) {
          base = 0.5f * (p0[pj] + p1[pj]);
        } else {
          base = 0.25f * ((p0[pj] + p0[pj + 1]) + (p1[pj] + p1[pj + 1]));
        }
        if (paired) {
          float n;
          if (odd_row) {
            n = row_sign * Signed(NodeHash(rh_own, j));
          } else {
            n = ((j & 2) != 0 ? -1.0f : 1.0f) * Signed(NodeHash(rh_own, j & ~std::int64_t{2}));
          }
          base += amp * n;
        }
        out[c] = base;
      }
    }
  }
}


// Windows of every level from `from` (exclusive) up to key.level.
struct Chain {
  std::vector<std::int64_t> row0, col0;
  std::vector<std::int32_t> rows, cols;
};
Chain WindowChain(const PatchKey& key, int from) {
  const auto n = static_cast<std::size_t>(key.level - from + 1);
  Chain ch;
  ch.row0.resize(n);
  ch.col0.resize(n);
  ch.rows.resize(n);
  ch.cols.resize(n);
  ch.row0[n - 1] = key.row0;
  ch.col0[n - 1] = key.col0;
  ch.rows[n - 1] = key.rows;
  ch.cols[n - 1] = key.cols;
  for (std::size_t k = n - 1; k > 0; --k) {
    ParentWindow(ch.row0[k], ch.rows[k], ch.row0[k - 1], ch.rows[k - 1]);
    ParentWindow(ch.col0[k], ch.cols[k], ch.col0[k - 1], ch.cols[k - 1]);
  }
  return ch;  // index k is level from + k
}

// Runs the levels 1.. of a chain from `first` (level index 0, filled by the
// caller) and returns the last level's samples. Intermediate levels live in
// per-thread scratch grids (no allocation, no page faults per patch); only
// the returned vector is new.
template <class Params>
std::vector<float> RunChain(const Chain& ch, Grid& first, Params&& params) {
  const std::size_t n = ch.row0.size();
  if (n == 1) return std::move(first.v);
  thread_local Grid scratch[2];
  const Grid* src = &first;
  for (std::size_t k = 1; k < n; ++k) {
    std::uint64_t seed = 0;
    float amp = 0.0f;
    Noise mode = Noise::kNone;
    params(k, seed, amp, mode);
    if (k + 1 == n) {
      Grid out;
      Refine(*src, ch.row0[k], ch.col0[k], ch.rows[k], ch.cols[k], seed, amp, mode, out);
      return std::move(out.v);
    }
    Grid& dst = scratch[k & 1];
    Refine(*src, ch.row0[k], ch.col0[k], ch.rows[k], ch.cols[k], seed, amp, mode, dst);
    src = &dst;
  }
  return {};
}

Patch ToPatch(const PatchKey& key, const PyramidConfig& p, std::vector<float> v) {
  Patch out;
  out.key = key;
  out.step = LevelStep(p, key.level);
  out.height = std::move(v);
  return out;
}

std::int64_t FloorDiv(double x, double cell) { return static_cast<std::int64_t>(std::floor(x / cell)); }

// Poisson count by inversion of one uniform, capped at kMaxPoisson.
int PoissonCount(double lambda, double u) {
  if (lambda <= 0.0) return 0;
  double p = std::exp(-lambda);
  double f = p;
  int n = 0;
  while (u > f && n < kMaxPoisson) {
    ++n;
    p *= lambda / n;
    f += p;
  }
  return n;
}

// Geometry of a window: latitude of row i and longitude of col j.
struct WindowGeo {
  double step{0.0};
  std::int64_t row0{0}, col0{0};
  std::int32_t rows{0}, cols{0};
  double Lat(std::int64_t i) const { return static_cast<double>(i) * step - kHalfPi; }
  double Lon(std::int64_t j) const { return static_cast<double>(j) * step - kPi; }
};

// Cells (I, J) of side `cell` [rad] whose objects (influence radius rmax
// [m]) can touch the window; calls f(I, J, lat_lo) in ascending I then J.
template <class F>
void ForEachCell(const WindowGeo& w, double radius, double cell, double rmax, F&& f) {
  const double dlat = rmax / radius;
  const double lat_a = w.Lat(w.row0) - dlat;
  const double lat_b = w.Lat(w.row0 + w.rows - 1) + dlat;
  const double lat_far = std::min(kHalfPi, std::max(std::abs(lat_a), std::abs(lat_b)));
  const double cmin = std::max(std::cos(lat_far), 1e-6);
  const double dlon = std::min(rmax / (radius * cmin), 2.0 * kPi);
  const double lon_a = w.Lon(w.col0) - dlon;
  const double lon_b = w.Lon(w.col0 + w.cols - 1) + dlon;
  const std::int64_t i0 = std::max<std::int64_t>(FloorDiv(lat_a + kHalfPi, cell), 0);
  const std::int64_t i1 = FloorDiv(std::min(lat_b, kHalfPi) + kHalfPi, cell);
  const std::int64_t j0 = FloorDiv(lon_a + kPi, cell);
  const std::int64_t j1 = FloorDiv(lon_b + kPi, cell);
  for (std::int64_t I = i0; I <= i1; ++I) {
    for (std::int64_t J = j0; J <= j1; ++J) f(I, J);
  }
}

// Objects of one cell of one size class, drawn from hashes: calls
// obj(lat, lon, u_size) in index order.
template <class F>
void CellObjects(std::uint64_t class_seed, std::int64_t I, std::int64_t J, double cell, double radius,
                 double density, F&& obj) {
  const double lat_lo = static_cast<double>(I) * cell - kHalfPi;
  const double lat_hi = std::min(lat_lo + cell, kHalfPi);
  if (lat_hi <= lat_lo) return;
  const double area = radius * radius * cell * (std::sin(lat_hi) - std::sin(lat_lo));
  const std::uint64_t h = NodeHash(RowHash(class_seed, I), J);
  const int n = PoissonCount(density * area, Unit(h));
  const double lon_lo = static_cast<double>(J) * cell - kPi;
  for (int k = 0; k < n; ++k) {
    const std::uint64_t a = SplitMix64(h + static_cast<std::uint64_t>(3 * k + 1));
    const std::uint64_t b = SplitMix64(h + static_cast<std::uint64_t>(3 * k + 2));
    const std::uint64_t c = SplitMix64(h + static_cast<std::uint64_t>(3 * k + 3));
    // Uniform in area: sin(lat) uniform between the cell's edges.
    const double s = std::sin(lat_lo) + Unit(a) * (std::sin(lat_hi) - std::sin(lat_lo));
    obj(std::asin(std::clamp(s, -1.0, 1.0)), lon_lo + Unit(b) * cell, Unit(c));
  }
}

// Samples of window w (heights `grid`, row-major) strictly within r_out [m]
// of the object at (lat, lon) on the sphere `radius` (local equirectangular
// distances: north radius dlat, east radius cos(lat) dlon): calls
// f(sample, r2) with the sample's height and its squared distance [m^2].
template <class F>
void ForEachSampleInDisc(const WindowGeo& w, float* grid, double radius, double lat, double lon, double r_out, F&& f) {
  const double r_out2 = r_out * r_out;
  const double cl = std::max(std::cos(lat), 1e-9);
  const auto i_lo = static_cast<std::int64_t>(std::ceil((lat - r_out / radius + kHalfPi) / w.step));
  const auto i_hi = static_cast<std::int64_t>(std::floor((lat + r_out / radius + kHalfPi) / w.step));
  const std::int64_t r_a = std::max(i_lo, w.row0), r_b = std::min(i_hi, w.row0 + w.rows - 1);
  for (std::int64_t i = r_a; i <= r_b; ++i) {
    const double dn = radius * (w.Lat(i) - lat);
    const double rem = r_out2 - dn * dn;
    if (rem <= 0.0) continue;
    const double half = std::sqrt(rem) / (radius * cl);
    const auto j_lo = static_cast<std::int64_t>(std::ceil((lon - half + kPi) / w.step));
    const auto j_hi = static_cast<std::int64_t>(std::floor((lon + half + kPi) / w.step));
    const std::int64_t c_a = std::max(j_lo, w.col0), c_b = std::min(j_hi, w.col0 + w.cols - 1);
    float* row = grid + static_cast<std::size_t>(i - w.row0) * static_cast<std::size_t>(w.cols);
    for (std::int64_t j = c_a; j <= c_b; ++j) {
      const double de = radius * cl * (w.Lon(j) - lon);
      const double r2 = dn * dn + de * de;
      if (r2 >= r_out2) continue;
      f(row[j - w.col0], r2);
    }
  }
}

// Size classes: geometric bins of ratio sqrt(2) from d_min to d_max.
std::vector<std::pair<double, double>> Bins(double d_min, double d_max) {
  std::vector<std::pair<double, double>> out;
  double lo = d_min;
  while (lo < d_max * (1.0 - 1e-12)) {
    const double hi = std::min(lo * std::sqrt(2.0), d_max);
    out.emplace_back(lo, hi);
    lo = hi;
  }
  return out;
}

}  // namespace

std::uint64_t LayerSeed(std::uint64_t seed, std::uint64_t layer) {
  return SplitMix64(seed ^ SplitMix64(layer * 0xA24BAED4963EE407ull + 0x9FB21C651E98DF25ull));
}

std::uint64_t ConfigTag(const CompositeConfig& c, std::uint64_t extra) {
  std::uint64_t h = SplitMix64(extra ^ 0x7E44A1ull);
  const auto mix = [&h](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    h = SplitMix64(h ^ b);
  };
  const auto mixi = [&h](std::uint64_t v) { h = SplitMix64(h ^ v); };
  mixi(c.common.seed);
  mix(c.common.radius);
  mix(c.common.pyramid.base_step);
  mixi(static_cast<std::uint64_t>(c.common.pyramid.max_level));
  mixi((c.base ? 1u : 0u) | (c.craters ? 2u : 0u) | (c.rocks ? 4u : 0u));
  mix(c.fractal.sigma0);
  mix(c.fractal.hurst);
  mixi(static_cast<std::uint64_t>(static_cast<std::int64_t>(c.fractal.coarsest_level)));
  mixi(static_cast<std::uint64_t>(c.enhanced.coarse_level));
  mix(c.enhanced.sigma0);
  mix(c.enhanced.hurst);
  for (double v : {c.crater.d_min, c.crater.d_max, c.crater.slope, c.crater.d_ref, c.crater.n_ref,
                   c.crater.depth_ratio, c.crater.rim_ratio, c.crater.ejecta_extent, c.crater.min_pixels}) {
    mix(v);
  }
  for (double v : {c.rock.k, c.rock.d_min, c.rock.d_max, c.rock.height_ratio, c.rock.min_pixels}) mix(v);
  return h;
}

void CheckKey(const PatchKey& key, const PyramidConfig& pyramid, const char* where) {
  const std::string w = std::string(where) + ": patch key";
  if (key.level < 0 || key.level > pyramid.max_level) {
    Bad(w, "level " + std::to_string(key.level) + " outside [0, " + std::to_string(pyramid.max_level) + "]");
  }
  if (key.rows <= 0 || key.cols <= 0) Bad(w, "rows and cols must be > 0");
  if (static_cast<std::int64_t>(key.rows) * key.cols > kMaxPatchPixels) Bad(w, "rows * cols exceeds kMaxPatchPixels");
  constexpr std::int64_t kLim = std::int64_t{1} << 50;
  if (key.row0 < -kLim || key.row0 > kLim || key.col0 < -kLim || key.col0 > kLim) {
    Bad(w, "row0/col0 out of range");
  }
}

// ---------------------------------------------------------------- fractal --
FractalTerrain::FractalTerrain(SynthCommon common, FractalConfig config)
    : common_(std::move(common)), config_(config) {
  const std::string w = "FractalTerrain";
  CheckCommon(common_, w);
  if (!std::isfinite(config_.sigma0) || config_.sigma0 < 0.0) Bad(w, "sigma0 must be finite and >= 0");
  if (!std::isfinite(config_.hurst) || config_.hurst <= 0.0 || config_.hurst > 1.0) Bad(w, "hurst must be in (0, 1]");
  if (config_.coarsest_level > 0 || config_.coarsest_level < -20) Bad(w, "coarsest_level must be in [-20, 0]");
}

double FractalTerrain::DisplacementSigma(int level) const {
  return config_.sigma0 * std::exp2(-config_.hurst * static_cast<double>(level));
}

Patch FractalTerrain::Generate(const PatchKey& key) const {
  CheckKey(key, common_.pyramid, "FractalTerrain::Generate");
  const int m0 = config_.coarsest_level;
  const Chain ch = WindowChain(key, m0);
  const float sqrt3 = std::sqrt(3.0f);  // U[-1,1) has std 1/sqrt(3)
  thread_local Grid coarsest;
  Grid own;
  Grid& g = ch.row0.size() == 1 ? own : coarsest;
  g.row0 = ch.row0[0];
  g.col0 = ch.col0[0];
  g.rows = ch.rows[0];
  g.cols = ch.cols[0];
  g.v.resize(static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols));
  {
    const std::uint64_t ls = LevelSeed(common_.seed, m0);
    const float amp = sqrt3 * static_cast<float>(DisplacementSigma(m0));
    for (std::int32_t r = 0; r < g.rows; ++r) {
      const std::uint64_t rh = RowHash(ls, g.row0 + r);
      float* out = g.Row(r);
      for (std::int32_t c = 0; c < g.cols; ++c) out[c] = amp * Signed(NodeHash(rh, g.col0 + c));
    }
  }
  std::vector<float> v = RunChain(ch, g, [&](std::size_t k, std::uint64_t& seed, float& amp, Noise& mode) {
    const int m = m0 + static_cast<int>(k);
    seed = LevelSeed(common_.seed, m);
    amp = sqrt3 * static_cast<float>(DisplacementSigma(m));
    mode = Noise::kFree;
  });
  return ToPatch(key, common_.pyramid, std::move(v));
}

// --------------------------------------------------------------- enhanced --
EnhancedTerrain::EnhancedTerrain(SynthCommon common, std::shared_ptr<const PatchGenerator> coarse,
                                 EnhancedConfig config)
    : common_(std::move(common)), coarse_(std::move(coarse)), config_(config) {
  const std::string w = "EnhancedTerrain";
  CheckCommon(common_, w);
  if (!coarse_) Bad(w, "coarse generator is null");
  if (coarse_->Pyramid().base_step != common_.pyramid.base_step) {
    Bad(w, "coarse generator's pyramid.base_step differs from this one's");
  }
  if (config_.coarse_level < 0 || config_.coarse_level > common_.pyramid.max_level ||
      config_.coarse_level > coarse_->Pyramid().max_level) {
    Bad(w, "coarse_level outside both pyramids");
  }
  if (!std::isfinite(config_.sigma0) || config_.sigma0 < 0.0) Bad(w, "sigma0 must be finite and >= 0");
  if (!std::isfinite(config_.hurst) || config_.hurst <= 0.0 || config_.hurst > 1.0) Bad(w, "hurst must be in (0, 1]");
}

Patch EnhancedTerrain::Generate(const PatchKey& key) const {
  CheckKey(key, common_.pyramid, "EnhancedTerrain::Generate");
  const int lc = config_.coarse_level;
  if (key.level <= lc) {
    Patch p = coarse_->Generate(key);
    return p;
  }
  const Chain ch = WindowChain(key, lc);
  PatchKey ck{lc, ch.row0[0], ch.col0[0], ch.rows[0], ch.cols[0]};
  Patch cp = coarse_->Generate(ck);
  if (cp.height.size() != static_cast<std::size_t>(ck.rows) * static_cast<std::size_t>(ck.cols)) {
    throw std::runtime_error("EnhancedTerrain: coarse generator returned a patch of the wrong size");
  }
  Grid g{ck.row0, ck.col0, ck.rows, ck.cols, std::move(cp.height)};
  const float sqrt3 = std::sqrt(3.0f);
  std::vector<float> v = RunChain(ch, g, [&](std::size_t k, std::uint64_t& seed, float& amp, Noise& mode) {
    const int m = lc + static_cast<int>(k);
    mode = (m - lc >= 2 && config_.sigma0 > 0.0) ? Noise::kPaired : Noise::kNone;
    amp = sqrt3 * static_cast<float>(config_.sigma0 * std::exp2(-config_.hurst * static_cast<double>(m)));
    seed = LevelSeed(common_.seed, m);
  });
  return ToPatch(key, common_.pyramid, std::move(v));
}

// ---------------------------------------------------------------- craters --
CraterField::CraterField(SynthCommon common, CraterConfig config)
    : common_(std::move(common)), config_(config), seed_(LayerSeed(common_.seed, 0xC2A7E2)) {
  const std::string w = "CraterField";
  CheckCommon(common_, w);
  RequireFinitePositive(config_.d_min, w, "d_min");
  RequireFinitePositive(config_.d_max, w, "d_max");
  if (config_.d_max <= config_.d_min) Bad(w, "d_max must be > d_min");
  RequireFinitePositive(config_.slope, w, "slope");
  RequireFinitePositive(config_.d_ref, w, "d_ref");
  if (!std::isfinite(config_.n_ref) || config_.n_ref < 0.0) Bad(w, "n_ref must be finite and >= 0");
  if (!std::isfinite(config_.depth_ratio) || config_.depth_ratio < 0.0) Bad(w, "depth_ratio must be >= 0");
  if (!std::isfinite(config_.rim_ratio) || config_.rim_ratio < 0.0) Bad(w, "rim_ratio must be >= 0");
  if (!std::isfinite(config_.ejecta_extent) || config_.ejecta_extent <= 1.0) Bad(w, "ejecta_extent must be > 1");
  RequireFinitePositive(config_.min_pixels, w, "min_pixels");
  if (config_.d_max / config_.d_min > 1e9) Bad(w, "d_max / d_min too large");
  for (const auto& [lo, hi] : Bins(config_.d_min, config_.d_max)) {
    SizeClass c;
    c.d_lo = lo;
    c.d_hi = hi;
    const auto n_gt = [&](double d) { return config_.n_ref * std::pow(d / config_.d_ref, -config_.slope); };
    c.density = n_gt(lo) - n_gt(hi);
    const double side = std::max(hi, std::sqrt(1.0 / std::max(c.density, 1e-300)));
    if (c.density * side * side > 32.0) Bad(w, "crater density too high (more than 32 per cell of side D)");
    c.cell = std::min(side / common_.radius, kPi / 2.0);
    classes_.push_back(c);
  }
}

double CraterField::Profile(double r, double d) const {
  const double x = 2.0 * r / d;
  const double hr = config_.rim_ratio * d;
  if (x <= 1.0) return hr - config_.depth_ratio * d * (1.0 - x * x);
  const double e = config_.ejecta_extent;
  if (x >= e) return 0.0;
  const double e3 = 1.0 / (e * e * e);
  return hr * (1.0 / (x * x * x) - e3) / (1.0 - e3);
}

double CraterField::ExpectedCumulative(double d) const {
  const double dd = std::clamp(d, config_.d_min, config_.d_max);
  if (d > config_.d_max) return 0.0;
  const auto n_gt = [&](double x) { return config_.n_ref * std::pow(x / config_.d_ref, -config_.slope); };
  return n_gt(dd) - n_gt(config_.d_max);
}

void CraterField::Apply(const PatchKey& key, float* height) const {
  const WindowGeo w{LevelStep(common_.pyramid, key.level), key.row0, key.col0, key.rows, key.cols};
  const double spacing = common_.radius * w.step;
  const double rad = common_.radius;
  const double b = config_.slope;
  for (std::size_t k = 0; k < classes_.size(); ++k) {
    const SizeClass& sc = classes_[k];
    if (sc.d_lo < config_.min_pixels * spacing) continue;
    const std::uint64_t cs = SplitMix64(seed_ ^ (k + 1));
    const double rmax = config_.ejecta_extent * sc.d_hi / 2.0;
    const double a_lo = std::pow(sc.d_lo, -b), a_hi = std::pow(sc.d_hi, -b);
    ForEachCell(w, rad, sc.cell, rmax, [&](std::int64_t I, std::int64_t J) {
      CellObjects(cs, I, J, sc.cell, rad, sc.density, [&](double lat, double lon, double u) {
        const double d = std::pow(a_lo - u * (a_lo - a_hi), -1.0 / b);
        ForEachSampleInDisc(w, height, rad, lat, lon, config_.ejecta_extent * d / 2.0,
                            [&](float& h, double r2) { h += static_cast<float>(Profile(std::sqrt(r2), d)); });
      });
    });
  }
}

Patch CraterField::Generate(const PatchKey& key) const {
  CheckKey(key, common_.pyramid, "CraterField::Generate");
  std::vector<float> h(static_cast<std::size_t>(key.rows) * static_cast<std::size_t>(key.cols), 0.0f);
  Apply(key, h.data());
  return ToPatch(key, common_.pyramid, std::move(h));
}

std::vector<Crater> CraterField::CratersIn(double lat0, double lat1, double lon0, double lon1) const {
  std::vector<Crater> out;
  if (!(lat1 > lat0) || !(lon1 > lon0)) return out;
  const double b = config_.slope;
  for (std::size_t k = 0; k < classes_.size(); ++k) {
    const SizeClass& sc = classes_[k];
    const std::uint64_t cs = SplitMix64(seed_ ^ (k + 1));
    const double a_lo = std::pow(sc.d_lo, -b), a_hi = std::pow(sc.d_hi, -b);
    const std::int64_t i0 = std::max<std::int64_t>(FloorDiv(lat0 + kHalfPi, sc.cell), 0);
    const std::int64_t i1 = FloorDiv(std::min(lat1, kHalfPi) + kHalfPi, sc.cell);
    const std::int64_t j0 = FloorDiv(lon0 + kPi, sc.cell), j1 = FloorDiv(lon1 + kPi, sc.cell);
    for (std::int64_t I = i0; I <= i1; ++I) {
      for (std::int64_t J = j0; J <= j1; ++J) {
        CellObjects(cs, I, J, sc.cell, common_.radius, sc.density, [&](double lat, double lon, double u) {
          if (lat < lat0 || lat >= lat1 || lon < lon0 || lon >= lon1) return;
          out.push_back(Crater{lat, lon, std::pow(a_lo - u * (a_lo - a_hi), -1.0 / b)});
        });
      }
    }
  }
  return out;
}

// ------------------------------------------------------------------ rocks --
RockField::RockField(SynthCommon common, RockConfig config)
    : common_(std::move(common)), config_(config), seed_(LayerSeed(common_.seed, 0x20C5)) {
  const std::string w = "RockField";
  CheckCommon(common_, w);
  if (!std::isfinite(config_.k) || config_.k <= 0.0 || config_.k >= 1.0) Bad(w, "k must be in (0, 1)");
  RequireFinitePositive(config_.d_min, w, "d_min");
  RequireFinitePositive(config_.d_max, w, "d_max");
  if (config_.d_max <= config_.d_min) Bad(w, "d_max must be > d_min");
  if (config_.d_max / config_.d_min > 1e6) Bad(w, "d_max / d_min too large");
  if (!std::isfinite(config_.height_ratio) || config_.height_ratio < 0.0) Bad(w, "height_ratio must be >= 0");
  RequireFinitePositive(config_.min_pixels, w, "min_pixels");
  q_ = 1.79 + 0.152 / config_.k;
  // Number density per unit diameter: n(D) = -dF/dD / (pi D^2 / 4).
  const double k = config_.k, q = q_;
  const auto n_of = [k, q](double d) { return 4.0 * k * q * std::exp(-q * d) / (kPi * d * d); };
  constexpr int kFine = 1024;  // Simpson intervals per class (even)
  constexpr int kTable = 128;  // inverse-CDF entries
  for (const auto& [lo, hi] : Bins(config_.d_min, config_.d_max)) {
    SizeClass c;
    c.d_lo = lo;
    c.d_hi = hi;
    // Cumulative count from lo, by Simpson on pairs of intervals.
    std::vector<double> cum(kFine / 2 + 1, 0.0), dd(kFine / 2 + 1, lo);
    const double h = (hi - lo) / kFine;
    for (int s = 0; s < kFine / 2; ++s) {
      const double x0 = lo + 2 * s * h;
      cum[static_cast<std::size_t>(s + 1)] =
          cum[static_cast<std::size_t>(s)] + h / 3.0 * (n_of(x0) + 4.0 * n_of(x0 + h) + n_of(x0 + 2 * h));
      dd[static_cast<std::size_t>(s + 1)] = x0 + 2 * h;
    }
    c.density = cum.back();
    c.cdf_d.resize(kTable + 1);
    std::size_t s = 0;
    for (int t = 0; t <= kTable; ++t) {
      const double target = c.density * t / kTable;
      while (s + 1 < cum.size() - 1 && cum[s + 1] < target) ++s;
      const double span = cum[s + 1] - cum[s];
      const double f = span > 0.0 ? std::clamp((target - cum[s]) / span, 0.0, 1.0) : 0.0;
      c.cdf_d[static_cast<std::size_t>(t)] = dd[s] + f * (dd[s + 1] - dd[s]);
    }
    c.cdf_d.front() = lo;
    c.cdf_d.back() = hi;
    const double side = std::max(hi, std::sqrt(4.0 / std::max(c.density, 1e-300)));
    if (c.density * side * side > 32.0) Bad(w, "rock density too high");
    c.cell = std::min(side / common_.radius, kPi / 2.0);
    classes_.push_back(std::move(c));
  }
}

double RockField::CumulativeArea(double d) const { return config_.k * std::exp(-q_ * d); }

namespace {
double DrawFromTable(const std::vector<double>& t, double u) {
  const double x = u * static_cast<double>(t.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), t.size() - 2);
  const double f = x - static_cast<double>(i);
  return t[i] + f * (t[i + 1] - t[i]);
}
}  // namespace

void RockField::Apply(const PatchKey& key, float* height) const {
  const WindowGeo w{LevelStep(common_.pyramid, key.level), key.row0, key.col0, key.rows, key.cols};
  const double spacing = common_.radius * w.step;
  const double rad = common_.radius;
  bool active = false;
  for (const SizeClass& sc : classes_) active = active || sc.d_lo >= config_.min_pixels * spacing;
  if (!active) return;
  thread_local std::vector<float> top;
  top.assign(static_cast<std::size_t>(key.rows) * static_cast<std::size_t>(key.cols), 0.0f);
  bool any = false;
  for (std::size_t k = 0; k < classes_.size(); ++k) {
    const SizeClass& sc = classes_[k];
    if (sc.d_lo < config_.min_pixels * spacing) continue;
    const std::uint64_t cs = SplitMix64(seed_ ^ (k + 1));
    ForEachCell(w, rad, sc.cell, sc.d_hi / 2.0, [&](std::int64_t I, std::int64_t J) {
      CellObjects(cs, I, J, sc.cell, rad, sc.density, [&](double lat, double lon, double u) {
        const double d = DrawFromTable(sc.cdf_d, u);
        const double r_out = d / 2.0;
        const double r_out2 = r_out * r_out;
        const double hmax = config_.height_ratio * d;
        ForEachSampleInDisc(w, top.data(), rad, lat, lon, r_out, [&](float& t, double r2) {
          t = std::max(t, static_cast<float>(hmax * std::sqrt(1.0 - r2 / r_out2)));
          any = true;
        });
      });
    });
  }
  if (!any) return;
  const std::size_t n = top.size();
  for (std::size_t i = 0; i < n; ++i) height[i] += top[i];
}

Patch RockField::Generate(const PatchKey& key) const {
  CheckKey(key, common_.pyramid, "RockField::Generate");
  std::vector<float> h(static_cast<std::size_t>(key.rows) * static_cast<std::size_t>(key.cols), 0.0f);
  Apply(key, h.data());
  return ToPatch(key, common_.pyramid, std::move(h));
}

std::vector<Rock> RockField::RocksIn(double lat0, double lat1, double lon0, double lon1) const {
  std::vector<Rock> out;
  if (!(lat1 > lat0) || !(lon1 > lon0)) return out;
  for (std::size_t k = 0; k < classes_.size(); ++k) {
    const SizeClass& sc = classes_[k];
    const std::uint64_t cs = SplitMix64(seed_ ^ (k + 1));
    const std::int64_t i0 = std::max<std::int64_t>(FloorDiv(lat0 + kHalfPi, sc.cell), 0);
    const std::int64_t i1 = FloorDiv(std::min(lat1, kHalfPi) + kHalfPi, sc.cell);
    const std::int64_t j0 = FloorDiv(lon0 + kPi, sc.cell), j1 = FloorDiv(lon1 + kPi, sc.cell);
    for (std::int64_t I = i0; I <= i1; ++I) {
      for (std::int64_t J = j0; J <= j1; ++J) {
        CellObjects(cs, I, J, sc.cell, common_.radius, sc.density, [&](double lat, double lon, double u) {
          if (lat < lat0 || lat >= lat1 || lon < lon0 || lon >= lon1) return;
          out.push_back(Rock{lat, lon, DrawFromTable(sc.cdf_d, u)});
        });
      }
    }
  }
  return out;
}

// -------------------------------------------------------------- composite --
CompositeTerrain::CompositeTerrain(CompositeConfig config, std::shared_ptr<const PatchGenerator> dem,
                                   std::shared_ptr<const ReferenceSurface> reference)
    : config_(std::move(config)), reference_(std::move(reference)) {
  CheckCommon(config_.common, "CompositeTerrain");
  if (dem) {
    SynthCommon c = config_.common;
    c.seed = LayerSeed(config_.common.seed, 1);
    base_ = std::make_shared<EnhancedTerrain>(c, std::move(dem), config_.enhanced);
  } else if (config_.base) {
    SynthCommon c = config_.common;
    c.seed = LayerSeed(config_.common.seed, 1);
    base_ = std::make_shared<FractalTerrain>(c, config_.fractal);
  }
  if (config_.craters) {
    SynthCommon c = config_.common;
    c.seed = LayerSeed(config_.common.seed, 2);
    craters_ = std::make_unique<CraterField>(c, config_.crater);
  }
  if (config_.rocks) {
    SynthCommon c = config_.common;
    c.seed = LayerSeed(config_.common.seed, 3);
    rocks_ = std::make_unique<RockField>(c, config_.rock);
  }
}

Patch CompositeTerrain::Generate(const PatchKey& key) const {
  CheckKey(key, config_.common.pyramid, "CompositeTerrain::Generate");
  Patch p;
  if (base_) {
    p = base_->Generate(key);
  } else {
    p = ToPatch(key, config_.common.pyramid,
                std::vector<float>(static_cast<std::size_t>(key.rows) * static_cast<std::size_t>(key.cols), 0.0f));
  }
  if (reference_) {
    const WindowGeo w{p.step, key.row0, key.col0, key.rows, key.cols};
    std::size_t n = 0;
    for (std::int32_t r = 0; r < key.rows; ++r) {
      const double lat = w.Lat(key.row0 + r);
      for (std::int32_t c = 0; c < key.cols; ++c) {
        p.height[n++] += static_cast<float>(reference_->Height(lat, w.Lon(key.col0 + c)));
      }
    }
  }
  if (craters_) craters_->Apply(key, p.height.data());
  if (rocks_) rocks_->Apply(key, p.height.data());
  return p;
}

}  // namespace edl::terrain
