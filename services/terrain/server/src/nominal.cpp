#include "edl/terrain/nominal.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "edl/csv.hpp"

namespace edl::terrain {

namespace {
bool Finite(const NominalSample& s) {
  return std::isfinite(s.t) && s.p_PB_P.allFinite() && s.v_PB_P.allFinite() && s.q_PB.coeffs().allFinite();
}
}  // namespace

NominalTrajectory::NominalTrajectory(std::vector<NominalSample> samples) : s_(std::move(samples)) {
  if (s_.size() < 2) throw std::invalid_argument("nominal trajectory: at least 2 samples needed, got " + std::to_string(s_.size()));
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (!Finite(s_[i]) || !(s_[i].q_PB.norm() > 0.0))
      throw std::invalid_argument("nominal trajectory: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(s_[i].t > s_[i - 1].t))
      throw std::invalid_argument("nominal trajectory: sample " + std::to_string(i) + " (t = " + std::to_string(s_[i].t) +
                                  " s) does not come after the one before");
    s_[i].q_PB.normalize();
  }
}

NominalSample NominalTrajectory::At(double t) const {
  NominalSample out;
  out.t = t;
  if (t <= s_.front().t || t >= s_.back().t) {
    const NominalSample& e = t <= s_.front().t ? s_.front() : s_.back();
    out.p_PB_P = e.p_PB_P + e.v_PB_P * (t - e.t);
    out.v_PB_P = e.v_PB_P;
    out.q_PB = e.q_PB;
    return out;
  }
  const auto it = std::upper_bound(s_.begin(), s_.end(), t, [](double x, const NominalSample& s) { return x < s.t; });
  const NominalSample& a = *(it - 1);
  const NominalSample& b = *it;
  const double h = b.t - a.t, u = (t - a.t) / h;
  // Cubic Hermite basis.
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u), h01 = u * u * (3 - 2 * u),
               h11 = u * u * (u - 1);
  out.p_PB_P = h00 * a.p_PB_P + h10 * h * a.v_PB_P + h01 * b.p_PB_P + h11 * h * b.v_PB_P;
  out.v_PB_P = (1 - u) * a.v_PB_P + u * b.v_PB_P;
  out.q_PB = a.q_PB.slerp(u, b.q_PB).normalized();
  return out;
}

NominalTrajectory ReadNominalTrajectory(const std::string& path, double rotation_rate) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the nominal trajectory file");
  const char* kCols[] = {"t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps",
                         "lat_deg", "lon_deg", "yaw_deg", "pitch_deg", "roll_deg"};
  constexpr std::size_t kN = sizeof kCols / sizeof kCols[0];
  std::string line;
  std::size_t lineno = 0;
  std::size_t col[kN];
  bool have_header = false;
  std::vector<NominalSample> samples;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string_view body = csv::Trim(csv::StripComment(line));
    if (body.empty()) continue;
    const auto f = csv::SplitFields(body);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!have_header) {
      std::map<std::string, std::size_t> idx;
      for (std::size_t i = 0; i < f.size(); ++i) idx[std::string(csv::Trim(f[i]))] = i;
      for (std::size_t c = 0; c < kN; ++c) {
        const auto it = idx.find(kCols[c]);
        if (it == idx.end()) throw std::runtime_error(where + "no column '" + kCols[c] + "' in the header");
        col[c] = it->second;
      }
      have_header = true;
      continue;
    }
    double v[kN];
    for (std::size_t c = 0; c < kN; ++c) {
      if (col[c] >= f.size() || !csv::ParseDouble(csv::Trim(f[col[c]]), v[c]))
        throw std::runtime_error(where + "column '" + kCols[c] + "': not a finite number");
    }
    const double t = v[0];
    const Vec3 p_N(v[1], v[2], v[3]), v_N(v[4], v[5], v[6]);
    const Mat3 R_PN = RotationNP(rotation_rate * t).transpose();
    const Vec3 w_N(0.0, 0.0, rotation_rate);
    NominalSample s;
    s.t = t;
    s.p_PB_P = R_PN * p_N;
    s.v_PB_P = R_PN * (v_N - w_N.cross(p_N));
    const double d = kDegToRad;
    const Mat3 R_LB = (Eigen::AngleAxisd(v[9] * d, Vec3::UnitZ()) * Eigen::AngleAxisd(v[10] * d, Vec3::UnitY()) *
                       Eigen::AngleAxisd(v[11] * d, Vec3::UnitX()))
                          .toRotationMatrix();
    s.q_PB = Quat(RotationPL(v[7] * d, v[8] * d) * R_LB).normalized();
    if (!samples.empty() && !(t > samples.back().t))
      throw std::runtime_error(where + "t_s = " + std::to_string(t) + " does not come after the line before");
    samples.push_back(s);
  }
  if (!have_header) throw std::runtime_error(path + ": empty nominal trajectory file (no header)");
  try {
    return NominalTrajectory(std::move(samples));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace edl::terrain
