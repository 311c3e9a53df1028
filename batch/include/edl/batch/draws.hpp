// Random draws of a batch campaign. Every draw is a pure function of the
// campaign seed, the case index, the parameter's position in the campaign
// (its stream) and the component: case 517 is the same case whatever ran
// before it, on whatever host, and adding a parameter at the end of `vary`
// changes no draw of the others. No <random> distribution is used (their
// algorithms are left open by the C++ standard); uniforms come from
// SplitMix64 (edl/rng.hpp) and normals from the inverse normal CDF.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace edl::batch {

// The run seed of case `index` of a campaign: in [0, 2^63).
std::uint64_t CaseSeed(std::uint64_t campaign_seed, std::uint64_t index);

// A uniform in the open interval (0, 1), 53 bits, for (seed, case, stream, k).
double Uniform01(std::uint64_t campaign_seed, std::uint64_t index, std::uint64_t stream, std::uint64_t k);

// Standard normal CDF, Phi(x) = erfc(-x / sqrt 2) / 2.
double NormalCdf(double x);

// Inverse of the standard normal CDF for p in (0, 1): Acklam's rational
// approximation (P. J. Acklam, "An algorithm for computing the inverse
// normal cumulative distribution function", 2003; relative error 1.15e-9)
// refined by one step of Halley's method on erfc, which brings it to about
// 1e-15. Throws std::domain_error outside (0, 1).
double InverseNormalCdf(double p);

// Lower-triangular L with L L^T = a (a symmetric, n x n, row-major), by
// Cholesky-Banachiewicz. Throws std::domain_error if a is not symmetric
// (relative 1e-12) or not positive definite.
std::vector<double> Cholesky(const std::vector<double>& a, std::size_t n);

}  // namespace edl::batch
