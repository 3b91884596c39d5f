#pragma once
// how a boat moves, as the calibration issue measures it on real and simulated tracks alike:
// speed over 1 s, time spent near dead upwind, turn rate by rudder, and how often hard rudder
// turns the boat through 90°. Pure functions of a track and its rudder commands.

#include <vector>

#include <nlohmann/json.hpp>

#include "sim2real/metrics.h"

namespace tacksim {

/// A track's motion statistics; NaN where there is nothing to measure.
struct MotionStats {
  long samples = 0;
  double speed_median_mps = 0.0, speed_p90_mps = 0.0;  ///< over 1 s: |p(t + 1 s) − p(t)| / Δt
  double speed_p25_mps = 0.0, speed_p75_mps = 0.0;
  double slow_share = 0.0;       ///< of the 1 s speeds below kSlowMps
  /// The heel on reaches (kReachFromDeg–kReachToDeg off the wind, the 1 s speed at least
  /// kSlowMps), signed by tack so that heel to leeward is positive: its mean, and the samples.
  double reach_heel_rad = 0.0;
  long reach_heel_samples = 0;
  /// Stays within kIronsDeg of dead upwind (runs of samples there, with a sample outside at both
  /// ends): how many, how long (median), the 1 s speed carried through them (median of the
  /// stays' medians), and the share that came out on the other tack (a tack, not a fall back).
  long irons_stays = 0;
  double irons_duration_median_s = 0.0, irons_speed_median_mps = 0.0, irons_crossed_share = 0.0;
  double upwind_share = 0.0;     ///< of samples heading within 45° of upwind
  double yaw_rate_median_rps[3] = {0.0, 0.0, 0.0};  ///< |yaw rate| at |rudder| in [0, 0.2), [0.2, 0.5), [0.5, ∞) rad
  long hard_onsets = 0;          ///< |rudder| rising through 0.5 rad with 8 s of track after
  long onsets_reaching_90 = 0;   ///< of them, turned 90° within 8 s
  /// shares of the 1 s speeds in bins of kSpeedBin m/s, and of the 1 s turn rates (|yaw rate|) in
  /// bins of kTurnBin rad/s; the last bin holds everything beyond.
  static constexpr double kSpeedBin = 0.05, kTurnBin = 0.1;
  static constexpr double kSlowMps = 0.15, kReachFromDeg = 30.0, kReachToDeg = 90.0, kIronsDeg = 30.0;
  static constexpr int kSpeedBins = 24, kTurnBins = 20;
  std::vector<double> speed_histogram, turn_histogram;
  nlohmann::ordered_json ToJson() const;
};

/// Pools several tracks' statistics (each track: its samples, its rudder commands at them, and
/// the wind's upwind direction; the heel from the track's roll, where it has one). Tracks are measured apart: no 1 s speed or turn spans two.
class MotionStatsPool {
 public:
  explicit MotionStatsPool(double upwind_rad) : upwind_rad_(upwind_rad) {}
  /// `rudder_rad[i]` is the rudder command at track sample i.
  void Add(const Track& track, const std::vector<double>& rudder_rad);
  MotionStats Stats() const;

 private:
  double upwind_rad_;
  std::vector<double> speeds_, yaw_rates_[3], turn_rates_, reach_heel_, irons_durations_, irons_speeds_;
  long samples_ = 0, upwind_ = 0, onsets_ = 0, reached_ = 0, irons_crossed_ = 0;
};

}  // namespace tacksim
