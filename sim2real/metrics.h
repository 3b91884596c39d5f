#pragma once
// sim-to-real metrics between two planar tracks sampled at one fixed rate: the time shift that
// aligns them, position and heading RMSE after alignment, discrete Fréchet and DTW distances,
// final-position error. Pure functions; the importers are in sim2real/mocap_log.h.

#include <vector>

#include <Eigen/Core>

namespace tacksim {

/// A track at a fixed rate: sample i is at t0 + i·dt.
struct Track2 {
  double t0_s = 0.0, dt_s = 0.025;
  std::vector<Eigen::Vector2d> p_m;
  std::vector<double> yaw_rad;  ///< empty when unknown
};

/// Linear resampling of (t, p, yaw) rows (t increasing) at `dt_s` from the first row.
Track2 Resample(const std::vector<double>& t_s, const std::vector<Eigen::Vector2d>& p_m,
                const std::vector<double>& yaw_rad, double dt_s);

/// RMS of the distances between samples i of `a` and i + shift of `b` over their overlap, m.
double ShiftedRmse(const Track2& a, const Track2& b, int shift);

/// The shift of `b` against `a` (in samples, within ±max_shift) that minimises ShiftedRmse;
/// ties go to the smallest |shift|.
int BestShift(const Track2& a, const Track2& b, int max_shift);

/// Discrete Fréchet distance (Eiter & Mannila 1994) between two polylines, m. With `band` >= 0
/// only couplings (i, j) with |j − i − offset| <= band are allowed (a Sakoe–Chiba band, widened to
/// hold both ends), which bounds the full distance from above; band < 0: all. O(n·band) time,
/// O(m) memory.
double DiscreteFrechet(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, int band = -1,
                       int offset = 0);

/// Dynamic time warping distance: the least sum of point distances along a monotone alignment,
/// divided by the alignment's length (a mean distance, m); `band` and `offset` as above.
double DtwMeanDistance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, int band = -1,
                       int offset = 0);

struct TrackComparison {
  int shift_samples = 0;
  double shift_s = 0.0;             ///< b's samples are this much later than a's matching ones
  int overlap = 0;                  ///< samples compared after the shift
  double position_rmse_m = 0.0;
  double heading_rmse_rad = 0.0;    ///< NaN when either track has no yaw
  double frechet_m = 0.0;
  double dtw_mean_m = 0.0;
  double final_position_error_m = 0.0;
};

/// All metrics of `b` against `a` (same dt), the shift searched within ±max_shift_s; Fréchet
/// and DTW within that band around the best shift.
TrackComparison Compare(const Track2& a, const Track2& b, double max_shift_s);

}  // namespace tacksim
