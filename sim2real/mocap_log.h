#pragma once
// real motion-capture logs in: OptiTrack Motive and Vicon CSV exports and plain CSV (t, x, y,
// yaw and any recorded commands, its columns named by the capture section), brought into the pool
// frame and cleaned, with a report of everything removed and why. Nothing is dropped or patched
// silently, and nothing is resampled: the kept samples are the log's own, at its own times.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sim/scene.h"

namespace tacksim {

/// The cleaning rules (docs/sim-to-real.md, "Cleaning").
struct CleaningOptions {
  double max_gap_s = 0.0;           ///< a longer gap splits the log; 0: the rule, max(0.5 s, 5 median intervals)
  double max_speed_mps = 3.0;       ///< the fastest the tracked body may move
  double max_yaw_rate_dps = 360.0;  ///< the fastest it may turn
  double jitter_m = 0.1;            ///< how far a sample may lie from the median of its neighbours
  double jitter_deg = 15.0;         ///< how far its heading may lie from theirs
  int neighbours = 5;               ///< the neighbours on each side whose median a sample is held to
  double neighbour_s = 1.0;         ///< ... when within this of it (a slow log's far samples lie off a turn)
  double min_run_s = 2.0;           ///< shorter runs between two impossible steps are dropped
  /// Estimate a compass's offset (a plain log's heading, capture.heading pose) from the course over
  /// ground on fast straight stretches, and a heel sensor's from the heel on reaches, each as the
  /// mean of the two tacks' (leeway and heel, to leeward, cancel between them), and remove them.
  bool offsets = true;
  double upwind_rad = 1.5707963267948966;  ///< where the wind comes from (the scene's control.upwind_deg): the tacks

  /// The gap limit for a log whose median sample interval is `median_s`.
  double GapLimit(double median_s) const;
};

struct LogSample {
  double t_s = 0.0;
  Eigen::Vector2d p_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double roll_rad = std::numeric_limits<double>::quiet_NaN();  ///< the heel, when the log has one (capture.roll)
};

/// Samples without a gap longer than the limit.
struct LogSegment {
  double t0_s = 0.0, t1_s = 0.0;
  std::vector<LogSample> samples;
};

/// Recorded actuator commands in tacksim's conventions (radians, positive rudder turns CCW), on
/// the log's clock.
struct LogCommands {
  std::string file;
  std::vector<double> t_s, rudder_rad, sheet_rad;
  long rows = 0;     ///< data rows read
  long skipped = 0;  ///< rows left out: an empty command cell, or a time not after the previous row's
};

/// Beyond these a log's numbers are not measurements (issue 15: 1e300 coordinates gave an RMSE
/// of inf, times near 1e300 ran for minutes): such rows are removed as `absurd`.
inline constexpr double kMaxLogTimeS = 1e9;        // 30 years
inline constexpr double kMaxLogPositionM = 1e5;    // 100 km

struct CleaningReport {
  std::string format;            ///< motive, vicon or plain
  std::string heading;           ///< pose or course (capture.heading)
  long rows = 0;                 ///< data rows read
  long headers = 0;              ///< the header row repeated inside the data (files joined), skipped
  long occluded = 0;             ///< rows with empty pose cells (marker occlusion)
  long zero = 0;                 ///< all-zero poses (a tracker's lost frame)
  long out_of_range = 0;         ///< a heading more than a turn from zero: not an angle
  long absurd = 0;               ///< a time or position no capture makes (over kMaxLogTimeS, kMaxLogPositionM, not finite)
  int first_absurd_line = 0;     ///< the file's line of the first absurd row (0: none)
  int first_backwards_line = 0;  ///< the first line whose time is before the previous kept row's (0: none)
  long repeated = 0;             ///< time not after the previous row, or its position repeated exactly (stale)
  long jumps = 0;                ///< far from the median of their neighbours: tracking jumps and glitches
  long jump_runs = 0;            ///< in runs shorter than min_run_s between two steps no boat could make
  long kept = 0;
  long steps = 0;                ///< steps no boat could make left between kept samples (both sides long)
  double median_interval_s = 0.0;  ///< of the kept samples
  double max_gap_s = 0.0;        ///< the gap limit applied (the rule's, or --max-gap-s)
  long gaps_bridged = 0;         ///< gaps over 1.5 median intervals but within the limit (no samples there)
  double bridged_s = 0.0;        ///< their total length
  long gaps_split = 0;           ///< gaps over the limit: a new segment starts
  double source_rate_hz = 0.0;   ///< from the file's metadata, or the median interval
  /// A compass's offset (added to every heading) and a heel sensor's (taken off every heel), as
  /// CleaningOptions::offsets estimates them; NaN when not estimated (`*_why` says why).
  double compass_offset_rad = std::numeric_limits<double>::quiet_NaN();
  double roll_offset_rad = std::numeric_limits<double>::quiet_NaN();
  long compass_samples[2] = {0, 0}, roll_samples[2] = {0, 0};  ///< used on each tack (starboard, port)
  std::string compass_why, roll_why;
  std::string body;              ///< the rigid body (Motive) or object (Vicon) read
  std::vector<std::string> bodies;  ///< every one the file holds
  /// "; N occluded; M repeated or back in time; time goes back at line L": the removals, for errors.
  std::string WhatWasRemoved() const;
  nlohmann::ordered_json ToJson(const std::vector<LogSegment>& segments, const CleaningOptions& o) const;
};

/// A sample the cleaning removed for where it was (not for a missing or stale pose): what a
/// picture of the log marks.
struct RemovedSample {
  double t_s = 0.0;
  Eigen::Vector2d p_m = Eigen::Vector2d::Zero();
  const char* reason = "";  ///< "jump" (outvoted by its neighbours) or "short run" (between two jumps)
};

struct RealLog {
  std::vector<LogSegment> segments;
  CleaningReport report;
  LogCommands commands;  ///< a plain log's own recorded commands (capture.rudder, capture.sheet); empty otherwise
  std::vector<RemovedSample> removed;  ///< the jumps and short runs removed, in time order

  /// Every kept sample in time order.
  std::vector<LogSample> Samples() const;
  double t0_s() const { return segments.front().t0_s; }
  double t1_s() const { return segments.back().t1_s; }
};

/// CleaningOptions::offsets: a compass's offset (when `compass`, and both tacks have enough fast,
/// straight samples) and a heel sensor's (both tacks with enough heel on reaches) estimated and
/// removed from `log`'s samples, the estimates in its report.
void RemoveOffsets(const CleaningOptions& o, bool compass, RealLog* log);

/// "motive" when the file starts with Motive's "Format Version" metadata row, "vicon" when it
/// starts with Vicon's "Objects" (or "Segments") block, "plain" when its header has the capture's
/// t, x and y columns; throws InputError naming `path` otherwise.
std::string DetectFormat(const std::string& text, const std::string& path, const CaptureParams& capture);

/// Reads, transforms and cleans a log. `format`: auto, motive, vicon or plain. Malformed files throw
/// InputError naming `path`:line; a log with no usable sample too.
RealLog ImportLog(const std::string& text, const std::string& path, const std::string& format,
                  const CaptureParams& capture, const CleaningOptions& options);

/// The t, rudder and sheet columns that `capture` names, mapped by it, `offset_s` added to the
/// times. False when the header lacks one of them; a cell that is not a number throws naming the
/// file and line.
bool ReadCommands(const std::string& text, const std::string& path, const CaptureParams& capture, double offset_s,
                  LogCommands* out);

}  // namespace tacksim
