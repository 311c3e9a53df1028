#include "edl/batch/draws.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "edl/rng.hpp"

namespace edl::batch {

std::uint64_t CaseSeed(std::uint64_t campaign_seed, std::uint64_t index) {
  // Two rounds so that neighbouring seeds and indices do not give related
  // run seeds; the top bit is dropped (scenario seeds are int64 >= 0).
  return SplitMix64(SplitMix64(campaign_seed) ^ SplitMix64(index ^ 0xC2B2AE3D27D4EB4Full)) >> 1;
}

double Uniform01(std::uint64_t campaign_seed, std::uint64_t index, std::uint64_t stream, std::uint64_t k) {
  std::uint64_t h = SplitMix64(campaign_seed ^ 0x632BE59BD9B4E019ull);
  h = SplitMix64(h ^ index);
  h = SplitMix64(h ^ (stream * 0x9E3779B97F4A7C15ull));
  h = SplitMix64(h ^ k);
  // (m + 0.5) / 2^53 with m in [0, 2^53): never 0, never 1.
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double InverseNormalCdf(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("InverseNormalCdf: p must be in (0, 1), got " + std::to_string(p));
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // Halley refinement (Acklam's note): e = Phi(x) - p, u = e sqrt(2 pi) exp(x^2/2).
  // Above p = 0.5, Phi(x) - p is computed as (1 - p) - Q(x) with Q = 1 - Phi
  // (1 - p is exact there), which keeps the digits of the upper tail.
  const double e = p > 0.5 ? (1.0 - p) - 0.5 * std::erfc(x / std::numbers::sqrt2)
                           : 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

std::vector<double> Cholesky(const std::vector<double>& a, std::size_t n) {
  if (a.size() != n * n) throw std::domain_error("Cholesky: the matrix is not " + std::to_string(n) + " x " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const double x = a[i * n + j];
      const double y = a[j * n + i];
      if (!std::isfinite(x) || std::fabs(x - y) > 1e-12 * std::max(std::fabs(x), std::fabs(y))) {
        throw std::domain_error("the matrix is not symmetric: element (" + std::to_string(i + 1) + ", " +
                                std::to_string(j + 1) + ") differs from (" + std::to_string(j + 1) + ", " +
                                std::to_string(i + 1) + ")");
      }
    }
  }
  std::vector<double> l(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      double s = a[i * n + j];
      for (std::size_t k = 0; k < j; ++k) s -= l[i * n + k] * l[j * n + k];
      if (i == j) {
        if (!(s > 0.0) || !std::isfinite(s)) {
          throw std::domain_error("the matrix is not positive definite (leading minor " + std::to_string(i + 1) +
                                  " is not positive)");
        }
        l[i * n + i] = std::sqrt(s);
      } else {
        l[i * n + j] = s / l[j * n + j];
      }
    }
  }
  return l;
}

}  // namespace edl::batch
