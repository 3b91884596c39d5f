#include "sim2real/metrics.h"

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

namespace {

// the columns j of row i inside the band |j − i − offset| ≤ band (all of them for band < 0).
struct Band {
  long band, offset, m;
  long Lo(long i) const { return band < 0 ? 0 : std::max(0L, i + offset - band); }
  long Hi(long i) const { return band < 0 ? m - 1 : std::min(m - 1, i + offset + band); }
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
    std::fill(cur.begin(), cur.end(), kInf);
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
    std::fill(cc.begin(), cc.end(), kInf);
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
  // both within the shift search's band around the aligned diagonal: O(n·band), not O(n·m).
  const int band = static_cast<int>(std::lround(max_shift_s / a.dt_s));
  c.frechet_m = DiscreteFrechet(a.p_m, b.p_m, band, c.shift_samples);
  c.dtw_mean_m = DtwMeanDistance(a.p_m, b.p_m, band, c.shift_samples);
  c.final_position_error_m = a.p_m.empty() || b.p_m.empty() ? kInf : (a.p_m.back() - b.p_m.back()).norm();
  return c;
}

}  // namespace tacksim
