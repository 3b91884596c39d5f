#pragma once
// real motion-capture logs in: OptiTrack Motive and Vicon CSV exports and plain t,x,y,yaw CSV, brought into
// the pool frame and cleaned, with a report of everything removed or filled and why. Nothing is
// dropped or patched silently.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sim/scene.h"

namespace tacksim {

struct CleaningOptions {
  double max_gap_s = 0.1;       ///< gaps up to this are filled by interpolation; longer ones split
  double max_speed_mps = 3.0;   ///< faster apparent motion between samples is a tracking jump
  double rate_hz = 40.0;        ///< the cleaned log's fixed rate
};

struct LogSample {
  double t_s = 0.0;
  Eigen::Vector2d p_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

struct LogSegment {
  double t0_s = 0.0, t1_s = 0.0;
  std::vector<LogSample> samples;  ///< at the fixed rate, from t0
};

struct CleaningReport {
  std::string format;            ///< motive, vicon or plain
  long rows = 0;                 ///< data rows read
  long occluded = 0;             ///< rows with empty pose cells (marker occlusion)
  long zero = 0;                 ///< all-zero poses (a tracker's lost frame)
  long repeated = 0;             ///< time not after the previous row, or the same pose repeated exactly
  long jumps = 0;                ///< faster than max_speed_mps from the previous kept sample
  long kept = 0;
  long gaps_filled = 0;          ///< gaps longer than 1.5 samples but within max_gap_s
  double filled_s = 0.0;
  long gaps_split = 0;           ///< gaps longer than max_gap_s: a new segment starts
  double source_rate_hz = 0.0;   ///< from the file's metadata, or the median row interval
  std::string body;              ///< the rigid body (Motive) or object (Vicon) read
  std::vector<std::string> bodies;  ///< every one the file holds
  nlohmann::ordered_json ToJson(const std::vector<LogSegment>& segments, const CleaningOptions& o) const;
};

struct RealLog {
  std::vector<LogSegment> segments;
  CleaningReport report;
};

/// "motive" when the text starts with Motive's "Format Version," metadata row, "vicon" when it
/// starts with Vicon's "Objects" (or "Segments") block, "plain" when its header has t, x, y and
/// yaw; throws InputError naming `path` otherwise.
std::string DetectFormat(const std::string& text, const std::string& path);

/// Reads, transforms and cleans a log. `format`: auto, motive, vicon or plain. Malformed files throw
/// InputError naming `path`:line. A byte-order mark and CRLF line ends are accepted.
RealLog ImportLog(const std::string& text, const std::string& path, const std::string& format,
                  const CaptureParams& frame, const CleaningOptions& options);

}  // namespace tacksim
