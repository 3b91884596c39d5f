#pragma once
// sim-to-real metrics between a simulated and a real planar track: the time shift that aligns
// them, position and heading RMSE at the real samples, discrete Fréchet and DTW distances,
// final-position error. Pure functions; the importers are in sim2real/mocap_log.h.

#include <vector>

#include <Eigen/Core>

namespace tacksim {

/// A planar track: samples at increasing times.
struct Track {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> p_m;
  std::vector<double> yaw_rad;  ///< empty when unknown
  std::vector<double> roll_rad;  ///< the heel (NaN where unknown); empty when the track has none
  bool has_yaw() const { return !yaw_rad.empty(); }
};

/// `track` at the times `t_s` (increasing) by linear interpolation, the heading (unless
/// `with_yaw` is false) the short way.
struct Sampled {
  std::vector<Eigen::Vector2d> p_m;
  std::vector<double> yaw_rad;  ///< empty when the track has none
  std::vector<double> roll_rad;  ///< empty when the track has none
  std::vector<char> inside;     ///< false where a time lies outside the track's span (p and yaw then 0)
};
Sampled SampleAt(const Track& track, const std::vector<double>& t_s, bool with_yaw = true);

/// RMS distance between each sample of `real` at t and `sim` at t − shift_s, over the real samples
/// inside the sim's span (their number in `n`), m; infinite when there are none.
double ShiftedRmse(const Track& sim, const Track& real, double shift_s, long* n = nullptr);

/// The shift within ±max_shift_s that minimises ShiftedRmse: a grid at `step_s` (at least
/// max_shift_s/100; on at most 2,000 of the real samples; ties to the smallest |shift|), then
/// golden-section refinement on all of them within a step of the best. 0 when max_shift_s is 0.
double BestShift(const Track& sim, const Track& real, double max_shift_s, double step_s);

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
  double shift_s = 0.0;             ///< the real clock minus the sim's at matching samples
  long compared = 0;                ///< real samples compared (inside the sim's span after the shift)
  double first_s = 0.0, last_s = 0.0;  ///< the first and last of them, on the real clock
  double position_rmse_m = 0.0;
  double heading_rmse_rad = 0.0;    ///< NaN when either track has no yaw
  double frechet_m = 0.0;           ///< the real samples against the sim at their times
  double dtw_mean_m = 0.0;
  double final_position_error_m = 0.0;  ///< at the last real sample compared
};

/// All metrics of `real` against `sim`, measured at the real samples (the sim, finer and
/// smooth, is interpolated there), the shift searched within ±max_shift_s on a grid of the sim's
/// median interval; Fréchet and DTW within a band of max(max_shift_s, 2 s), on the compared
/// samples thinned to the sim's rate when the log is finer.
TrackComparison Compare(const Track& sim, const Track& real, double max_shift_s);

}  // namespace tacksim
