#include "sim2real/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/quantile.h"
#include "models/param.h"

namespace tacksim {

Sampled SampleAt(const Track& tr, const std::vector<double>& t, bool with_yaw) {
  Sampled out;
  const bool yaw = with_yaw && tr.has_yaw();
  out.p_m.assign(t.size(), Eigen::Vector2d::Zero());
  out.inside.assign(t.size(), 0);
  if (yaw) out.yaw_rad.assign(t.size(), 0.0);
  const bool roll = !tr.roll_rad.empty();
  if (roll) out.roll_rad.assign(t.size(), 0.0);
  if (tr.t_s.empty()) return out;
  size_t k = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < tr.t_s.front() || t[i] > tr.t_s.back()) continue;
    while (k + 1 < tr.t_s.size() && tr.t_s[k + 1] <= t[i]) ++k;
    const size_t m = std::min(k + 1, tr.t_s.size() - 1);
    const double a = m == k ? 0.0 : (t[i] - tr.t_s[k]) / (tr.t_s[m] - tr.t_s[k]);
    out.p_m[i] = tr.p_m[k] + a * (tr.p_m[m] - tr.p_m[k]);
    if (yaw) out.yaw_rad[i] = WrapAngle(tr.yaw_rad[k] + a * WrapAngle(tr.yaw_rad[m] - tr.yaw_rad[k]));
    if (roll) out.roll_rad[i] = tr.roll_rad[k] + a * (tr.roll_rad[m] - tr.roll_rad[k]);
    out.inside[i] = 1;
  }
  return out;
}

namespace {

std::vector<double> Shifted(const std::vector<double>& t, double shift) {
  std::vector<double> s(t);
  for (double& x : s) x -= shift;
  return s;
}

}  // namespace

double ShiftedRmse(const Track& sim, const Track& real, double shift_s, long* n) {
  const Sampled at = SampleAt(sim, Shifted(real.t_s, shift_s), false);
  double sum = 0.0;
  long count = 0;
  for (size_t i = 0; i < at.p_m.size(); ++i) {
    if (!at.inside[i]) continue;
    sum += (at.p_m[i] - real.p_m[i]).squaredNorm();
    ++count;
  }
  if (n) *n = count;
  return count ? std::sqrt(sum / count) : kInf;
}

double BestShift(const Track& sim, const Track& real, double max_shift_s, double step_s) {
  if (!(max_shift_s > 0.0) || !(step_s > 0.0)) return 0.0;
  // the grid on at most 2,000 of the real samples (evenly taken), at most 100 steps a side: it only
  // has to find the basin the golden section then refines on all of them.
  step_s = std::max(step_s, max_shift_s / 100.0);
  const long steps = static_cast<long>(std::floor(max_shift_s / step_s + 1e-9));
  const size_t every = std::max<size_t>(1, real.t_s.size() / 2000);
  Track few;
  for (size_t i = 0; i < real.t_s.size(); i += every) {
    few.t_s.push_back(real.t_s[i]);
    few.p_m.push_back(real.p_m[i]);
  }
  double best = 0.0, best_rmse = ShiftedRmse(sim, few, 0.0);
  for (long d = 1; d <= steps; ++d) {
    for (const double s : {-d * step_s, d * step_s}) {
      const double r = ShiftedRmse(sim, few, s);
      if (r < best_rmse - 1e-15) best_rmse = r, best = s;
    }
  }
  best_rmse = ShiftedRmse(sim, real, best);
  // golden-section search within a step either side (the grid's best bounds the minimum there).
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = std::max(-max_shift_s, best - step_s), hi = std::min(max_shift_s, best + step_s);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = ShiftedRmse(sim, real, x1), f2 = ShiftedRmse(sim, real, x2);
  for (int it = 0; it < 30; ++it) {
    if (f1 < f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = ShiftedRmse(sim, real, x1);
    else lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = ShiftedRmse(sim, real, x2);
  }
  const double x = 0.5 * (lo + hi);
  return ShiftedRmse(sim, real, x) < best_rmse ? x : best;
}

namespace {

// the columns j of row i inside the band |j − i − offset| ≤ band (all of them for band < 0).
struct Band {
  long band, offset, m;
  long Lo(long i) const { return band < 0 ? 0 : std::max(0L, i + offset - band); }
  long Hi(long i) const { return band < 0 ? m - 1 : std::min(m - 1, i + offset + band); }
  /// Sets row i's cells that the recurrence reads to `v`: its band and one cell either side. The
  /// band moves by at most one column a row, so nothing else of the row before is ever read; a
  /// whole-row fill made the banded O(n·band) tables O(n·m) again (8 minutes for 2.8M samples).
  template <class T>
  void Clear(std::vector<T>& row, long i, T v) const {
    const long lo = std::max(0L, Lo(i) - 1), hi = std::min(m - 1, Hi(i) + 1);
    std::fill(row.begin() + lo, row.begin() + hi + 1, v);
  }
};

Band MakeBand(size_t n, size_t m, int band, int offset) {
  Band b{band, offset, static_cast<long>(m)};
  // the band must hold both corners, or no alignment fits in it.
  if (band >= 0) {
    const long end_off = static_cast<long>(m) - static_cast<long>(n) - offset;
    b.band = std::max({static_cast<long>(band), std::abs(static_cast<long>(offset)), std::abs(end_off)});
  }
  return b;
}

}  // namespace

double DiscreteFrechet(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, int band,
                       int offset) {
  if (a.empty() || b.empty()) return kInf;
  const Band w = MakeBand(a.size(), b.size(), band, offset);
  std::vector<double> prev(b.size(), kInf), cur(b.size(), kInf);
  for (long i = 0; i < static_cast<long>(a.size()); ++i) {
    w.Clear(cur, i, kInf);
    for (long j = w.Lo(i); j <= w.Hi(i); ++j) {
      const double d = (a[static_cast<size_t>(i)] - b[static_cast<size_t>(j)]).norm();
      double reach;
      if (i == 0 && j == 0) reach = d;
      else if (i == 0) reach = std::max(cur[static_cast<size_t>(j - 1)], d);
      else if (j == 0) reach = std::max(prev[0], d);
      else
        reach = std::max(std::min({prev[static_cast<size_t>(j)], prev[static_cast<size_t>(j - 1)], cur[static_cast<size_t>(j - 1)]}), d);
      cur[static_cast<size_t>(j)] = reach;
    }
    std::swap(prev, cur);
  }
  return prev.back();
}

double DtwMeanDistance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, int band,
                       int offset) {
  if (a.empty() || b.empty()) return kInf;
  const Band w = MakeBand(a.size(), b.size(), band, offset);
  // cost and length of the best alignment ending at (i, j).
  std::vector<double> pc(b.size(), kInf), cc(b.size(), kInf);
  std::vector<long> pl(b.size(), 0), cl(b.size(), 0);
  for (long i = 0; i < static_cast<long>(a.size()); ++i) {
    w.Clear(cc, i, kInf);
    for (long j = w.Lo(i); j <= w.Hi(i); ++j) {
      const size_t u = static_cast<size_t>(j);
      const double d = (a[static_cast<size_t>(i)] - b[u]).norm();
      double c = kInf;
      long l = 0;
      if (i == 0 && j == 0) {
        c = 0.0;
      } else if (i == 0) {
        c = cc[u - 1], l = cl[u - 1];
      } else if (j == 0) {
        c = pc[0], l = pl[0];
      } else {
        c = pc[u - 1], l = pl[u - 1];  // diagonal first: ties keep the shorter path
        if (pc[u] < c) c = pc[u], l = pl[u];
        if (cc[u - 1] < c) c = cc[u - 1], l = cl[u - 1];
      }
      cc[u] = c + d;
      cl[u] = l + 1;
    }
    std::swap(pc, cc);
    std::swap(pl, cl);
  }
  return pc.back() / static_cast<double>(pl.back());
}

TrackComparison Compare(const Track& sim, const Track& real, double max_shift_s) {
  TrackComparison c;
  std::vector<double> dts;
  for (size_t i = 1; i < sim.t_s.size(); ++i) dts.push_back(sim.t_s[i] - sim.t_s[i - 1]);
  const double step = dts.empty() ? 0.0 : Median(dts);
  c.shift_s = BestShift(sim, real, max_shift_s, step);
  const Sampled at = SampleAt(sim, Shifted(real.t_s, c.shift_s));
  const bool yaw = sim.has_yaw() && real.has_yaw();
  std::vector<Eigen::Vector2d> a, b;  // the sim and the real samples compared
  double sum = 0.0, yaw_sum = 0.0;
  std::vector<double> real_dts;
  for (size_t i = 0; i < at.p_m.size(); ++i) {
    if (!at.inside[i]) continue;
    if (!a.empty()) real_dts.push_back(real.t_s[i] - c.last_s);
    if (a.empty()) c.first_s = real.t_s[i];
    c.last_s = real.t_s[i];
    a.push_back(at.p_m[i]);
    b.push_back(real.p_m[i]);
    sum += (a.back() - b.back()).squaredNorm();
    if (yaw) yaw_sum += std::pow(WrapAngle(at.yaw_rad[i] - real.yaw_rad[i]), 2);
  }
  c.compared = static_cast<long>(a.size());
  const double n = static_cast<double>(std::max(1L, c.compared));
  c.position_rmse_m = c.compared ? std::sqrt(sum / n) : kInf;
  c.heading_rmse_rad = yaw && c.compared ? std::sqrt(yaw_sum / n) : std::numeric_limits<double>::quiet_NaN();
  // both within a band around the aligned diagonal: O(n·band), not O(n²).
  const double real_dt = real_dts.empty() ? 1.0 : Median(real_dts);
  // a real log finer than the sim's track is thinned to the sim's rate for these two (O(n·band)).
  const size_t every = std::max<long>(1, std::lround(step / real_dt));
  std::vector<Eigen::Vector2d> a2, b2;
  for (size_t i = 0; i < a.size(); i += every) a2.push_back(a[i]), b2.push_back(b[i]);
  const int band = static_cast<int>(std::lround(std::max(max_shift_s, 2.0) / (real_dt * every)));
  c.frechet_m = DiscreteFrechet(a2, b2, band, 0);
  c.dtw_mean_m = DtwMeanDistance(a2, b2, band, 0);
  c.final_position_error_m = a.empty() ? kInf : (a.back() - b.back()).norm();
  return c;
}

}  // namespace tacksim
