#include "sim/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/param.h"

namespace tacksim {

Track2 Resample(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& p, const std::vector<double>& yaw,
                double dt) {
  Track2 out;
  out.dt_s = dt;
  if (t.empty()) return out;
  out.t0_s = t.front();
  const bool has_yaw = yaw.size() == t.size();
  size_t j = 0;
  for (long i = 0;; ++i) {
    const double ti = t.front() + i * dt;
    if (ti > t.back() + 1e-9) break;
    while (j + 1 < t.size() && t[j + 1] <= ti) ++j;
    const size_t k = std::min(j + 1, t.size() - 1);
    const double a = k == j || t[k] <= t[j] ? 0.0 : (ti - t[j]) / (t[k] - t[j]);
    out.p_m.push_back(p[j] + a * (p[k] - p[j]));
    if (has_yaw) out.yaw_rad.push_back(WrapAngle(yaw[j] + a * WrapAngle(yaw[k] - yaw[j])));
  }
  return out;
}

double ShiftedRmse(const Track2& a, const Track2& b, int shift) {
  double sum = 0.0;
  long n = 0;
  for (long i = std::max(0, -shift); i < static_cast<long>(a.p_m.size()); ++i) {
    const long j = i + shift;
    if (j >= static_cast<long>(b.p_m.size())) break;
    sum += (a.p_m[static_cast<size_t>(i)] - b.p_m[static_cast<size_t>(j)]).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : kInf;
}

int BestShift(const Track2& a, const Track2& b, int max_shift) {
  int best = 0;
  double best_rmse = ShiftedRmse(a, b, 0);
  for (int d = 1; d <= max_shift; ++d) {
    for (const int s : {-d, d}) {
      const double r = ShiftedRmse(a, b, s);
      if (r < best_rmse - 1e-15) {
        best_rmse = r;
        best = s;
      }
    }
  }
  return best;
}

double DiscreteFrechet(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || b.empty()) return kInf;
  std::vector<double> prev(b.size()), cur(b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      const double d = (a[i] - b[j]).norm();
      double reach;
      if (i == 0 && j == 0) reach = d;
      else if (i == 0) reach = std::max(cur[j - 1], d);
      else if (j == 0) reach = std::max(prev[0], d);
      else reach = std::max(std::min({prev[j], prev[j - 1], cur[j - 1]}), d);
      cur[j] = reach;
    }
    std::swap(prev, cur);
  }
  return prev.back();
}

double DtwMeanDistance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || b.empty()) return kInf;
  // cost and length of the best alignment ending at (i, j).
  std::vector<double> pc(b.size()), cc(b.size());
  std::vector<long> pl(b.size()), cl(b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      const double d = (a[i] - b[j]).norm();
      double c = 0.0;
      long l = 0;
      if (i == 0 && j == 0) {
      } else if (i == 0) {
        c = cc[j - 1], l = cl[j - 1];
      } else if (j == 0) {
        c = pc[0], l = pl[0];
      } else {
        c = pc[j - 1], l = pl[j - 1];  // diagonal first: ties keep the shorter path
        if (pc[j] < c) c = pc[j], l = pl[j];
        if (cc[j - 1] < c) c = cc[j - 1], l = cl[j - 1];
      }
      cc[j] = c + d;
      cl[j] = l + 1;
    }
    std::swap(pc, cc);
    std::swap(pl, cl);
  }
  return pc.back() / static_cast<double>(pl.back());
}

TrackComparison Compare(const Track2& a, const Track2& b, double max_shift_s) {
  TrackComparison c;
  c.shift_samples = BestShift(a, b, static_cast<int>(std::lround(max_shift_s / a.dt_s)));
  c.shift_s = c.shift_samples * a.dt_s;
  c.position_rmse_m = ShiftedRmse(a, b, c.shift_samples);
  double sum = 0.0;
  long n = 0, overlap = 0;
  const bool yaw = a.yaw_rad.size() == a.p_m.size() && b.yaw_rad.size() == b.p_m.size();
  for (long i = std::max(0, -c.shift_samples); i < static_cast<long>(a.p_m.size()); ++i) {
    const long j = i + c.shift_samples;
    if (j >= static_cast<long>(b.p_m.size())) break;
    ++overlap;
    if (yaw) {
      const double e = WrapAngle(a.yaw_rad[static_cast<size_t>(i)] - b.yaw_rad[static_cast<size_t>(j)]);
      sum += e * e;
      ++n;
    }
  }
  c.overlap = static_cast<int>(overlap);
  c.heading_rmse_rad = n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
  c.frechet_m = DiscreteFrechet(a.p_m, b.p_m);
  c.dtw_mean_m = DtwMeanDistance(a.p_m, b.p_m);
  c.final_position_error_m = a.p_m.empty() || b.p_m.empty() ? kInf : (a.p_m.back() - b.p_m.back()).norm();
  return c;
}

}  // namespace tacksim
