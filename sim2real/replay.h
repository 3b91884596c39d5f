#pragma once
// a real log replayed: the sim started where and as the real boat started, driven by the log's
// recorded rudder and sheet (open loop) or, when it has none, by the scene's policy (closed loop),
// then compared with the log — whole, or in consecutive windows each started afresh from the log
// (multiple shooting), which is what a calibration minimises.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/episode.h"
#include "sim/scene.h"
#include "sim2real/compare.h"

namespace tacksim {

/// The recorded commands at `t` (linear between rows, held at the ends). `*cursor` (0 at first)
/// keeps where the last call found its time, so that calls in increasing time cost O(1).
void CommandsAt(const LogCommands& c, double t, size_t* cursor, double* rudder, double* sheet);

/// The recorded commands as an episode's actuator source: at the sim's time t, CommandsAt(t + t0_s).
/// `cmd` must outlive the source and its copies.
Episode::ActuatorSource CommandPlayback(const LogCommands& cmd, double t0_s);

/// The command sources of a pool's recorded boats (RunFleet's `sources`): each boat's `commands`
/// file read with the scene's capture mapping into `(*keep)[i]` (which the sources point into),
/// replayed from its first row at the pool's t = 0. InputError naming the boat and file when a
/// file lacks the columns or has fewer than two rows.
std::vector<Episode::ActuatorSource> RecordedBoatSources(const Scene& scene, std::vector<LogCommands>* keep);

/// A sim trajectory as a track, its times moved by `t0_s` (onto a log's clock).
Track TrackOf(const std::vector<TrajectoryRow>& rows, double t0_s);

/// The boat's state at a time, from a least-squares parabola through the log's samples around it.
struct FittedStart {
  bool ok = false;
  std::string why;  ///< when not ok
  int samples = 0;  ///< used by the fit
  Eigen::Vector2d p_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0, surge_mps = 0.0, sway_mps = 0.0, yaw_rate_rps = 0.0;
  double heel_rad = 0.0;  ///< the roll's parabola at t_s, when every sample near it has one (else 0: upright)
};

/// Fits x, y and the unwrapped heading as parabolas in time through the samples within ±span_s/2
/// of `t_s` (at least 4): the position and heading are their values at t_s, the surge and sway
/// their velocity there in the boat's frame, the yaw rate the heading's slope.
FittedStart FitStart(const std::vector<LogSample>& samples, double t_s, double span_s);

struct ReplayOptions {
  ReplayOptions() { compare.max_shift_s = 0.0; }  // on the log's own clock unless a search is asked for
  CompareOptions compare;          ///< how the log is read and compared
  std::string commands;            ///< a CSV of t, rudder, sheet for a log that has none (capture's columns)
  double commands_offset_s = 0.0;  ///< added to the commands' times to put them on the log's clock
  std::string policy;              ///< a Q-table for the closed loop (empty: trained now)
  uint64_t seed = 0;               ///< of the sim's gusts and sensor noise (every window the same)
  std::string version;             ///< tacksim's, for sim/summary.json
  bool stop_at_contact = false;    ///< end at the first wall or obstacle contact (else record it and go on)
  double fit_span_s = 0.0;         ///< the start state's fit spans this (0: 10 median sample intervals)
  double window_s = 0.0;           ///< > 0: replay in consecutive windows of this length
  int jobs = 0;                    ///< threads for the windows (0: one per core)
  bool window_trajectories = false;  ///< write each window's sim track (windows/NNNN.csv)
  /// A window's first this many seconds also measure surge speed, yaw rate and heel at the real
  /// samples (multiple shooting: each window starts from the log's state): WindowResult::shoot.
  double shoot_s = 2.0;
  /// A window not begun by then is not run (status kOutOfTime): how `fit` keeps its --budget-s.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// The status of a window that ReplayOptions::deadline kept from running.
inline constexpr const char* kOutOfTime = "not run: out of time";

/// One window of a windowed replay.
struct WindowResult {
  int index = 0;
  double t0_s = 0.0, t1_s = 0.0;  ///< on the log's clock
  double start_s = 0.0;          ///< where the sim started: t0, or the first fittable sample in the first half
  double end_s = 0.0;            ///< the last real sample compared (in the second half)
  std::string status = "ok";     ///< ok, or why it was skipped (no samples where they are needed)
  FittedStart start;
  long samples = 0;              ///< real samples compared
  double end_position_error_m = 0.0, end_heading_error_rad = 0.0;  ///< at the last real sample
  double position_rmse_m = 0.0, heading_rmse_rad = 0.0;
  /// distance sailed from the window's start to its end, real and sim, measured alike: along the
  /// compared samples thinned to one a second (so that tracking jitter does not add up).
  double real_distance_m = 0.0, sim_distance_m = 0.0;
  int contacts = 0;              ///< wall and obstacle contacts begun in the window
  /// Over the window's first ReplayOptions::shoot_s, the mean absolute error at the real samples
  /// of surge speed and yaw rate (each from the samples half a second either side, sim and real
  /// alike, so that the capture's ~2 Hz position steps average out) and of heel (where the log has
  /// one); the samples each used (0: that error is not known).
  struct Shoot {
    double surge_mps = 0.0, yaw_rate_rps = 0.0, heel_rad = 0.0;
    long motion_samples = 0, heel_samples = 0;
  } shoot;
  std::vector<TrajectoryRow> trajectory;  ///< the sim's, when asked for
};

/// A log with its recorded commands, ready to replay (read once; windows share it).
struct LoadedLog {
  std::string path;
  RealLog log;
  std::vector<LogSample> samples;
  LogCommands commands;  ///< empty: none
};
LoadedLog LoadLog(const std::string& real_path, const ReplayOptions& o);

/// Replays every window of `log` in `scene` on `o.jobs` threads; the same result for any number.
std::vector<WindowResult> ReplayWindows(const LoadedLog& log, const Scene& scene, const ReplayOptions& o);

struct ReplayResult {
  nlohmann::ordered_json report;  ///< the comparison (report.json)
  std::string line;               ///< a one-line summary for the terminal
  std::string sim_trajectory;     ///< the replayed trajectory.csv (empty for windows)
};

/// Replays `real_path` in `scene` (fully resolved: the same scene serves the replay and the
/// comparison's goal and clearance) into `out`: sim/trajectory.csv, sim/summary.json, then the
/// comparison's files; with `o.window_s`, windows.csv and report.json instead.
ReplayResult ReplayToDir(const std::string& real_path, const Scene& scene, const ReplayOptions& o,
                         const std::string& out);

}  // namespace tacksim
