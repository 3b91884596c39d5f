#pragma once
// The log formats' readers, inside sim2real only (mocap_log.h is the interface): a file's rows to
// pool-frame poses as read, and its recorded commands.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/csv.h"
#include "sim2real/mocap_log.h"

namespace tacksim {

// one row as read, before cleaning: pool-frame pose, or occluded.
struct RawPose {
  int line = 0;  // in the file, for messages
  double t = 0.0;
  bool occluded = false, zero = false, bad_yaw = false;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  double roll = std::numeric_limits<double>::quiet_NaN();  // the heel, when the log has one
  std::vector<double> values;  // the row's pose numbers, for spotting an all-zero (lost) frame
};

// the poses of `rows` in `format` (motive, vicon or plain; not auto), each row's counts in `rep`.
std::vector<RawPose> ReadRawPoses(const std::vector<CsvRow>& rows, const std::string& path, const std::string& format,
                                  const CaptureParams& capture, CleaningReport* rep);

// the commands of a plain log's rows (false when it has no rudder and sheet columns).
bool CommandsOf(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& capture,
                double offset_s, LogCommands* out);

}  // namespace tacksim
