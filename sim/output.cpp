#include "sim/output.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "base/format.h"
#include "sim/scene_io.h"

namespace tacksim {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kGoal: return "goal";
    case Outcome::kGoalAdjacent: return "goal_adjacent";
    case Outcome::kCollision: return "collision";
    case Outcome::kWall: return "wall";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kDiverged: return "diverged";
  }
  return "unknown";
}

const char* GuidanceModeName(GuidanceMode m) {
  switch (m) {
    case GuidanceMode::kHold: return "hold";
    case GuidanceMode::kCoarse: return "coarse";
    case GuidanceMode::kFine: return "fine";
    case GuidanceMode::kGoal: return "goal";
  }
  return "unknown";
}

const char* GuidanceActionName(GuidanceAction a) {
  switch (a) {
    case GuidanceAction::kNone: return "";
    case GuidanceAction::kLeft: return "left";
    case GuidanceAction::kRight: return "right";
    case GuidanceAction::kUp: return "up";
    case GuidanceAction::kApproach: return "approach";
    case GuidanceAction::kRecover: return "recover";
    case GuidanceAction::kHold: return "hold";
  }
  return "unknown";
}

namespace {

// the most characters a row can take: 21 numbers, two names, two cell indices, 24 commas and
// the line's end.
constexpr size_t kMaxRowChars = 21 * kMaxDoubleChars + 2 * 16 + 2 * 11 + 24 + 1;

char* PutText(char* p, const char* text) {
  const size_t n = std::strlen(text);
  return static_cast<char*>(std::memcpy(p, text, n)) + n;
}

}  // namespace

std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows) {
  // one buffer, each row written in place (a string per number cost a quarter of `tacksim hold`).
  static constexpr char kHeader[] =
      "t,x,y,z,roll,pitch,yaw,u,v,r,rudder,sail,heading_set,mode,action,clearance,"
      "sheet,wind_x,wind_y,awa,mocap_x,mocap_y,mocap_yaw,cell_col,cell_row\n";
  std::string out(kHeader);
  size_t used = out.size();
  for (const TrajectoryRow& r : rows) {
    if (out.size() - used < kMaxRowChars) out.resize(std::max(2 * out.size(), used + 64 * kMaxRowChars));
    char* const start = out.data() + used;
    char* p = start;
    for (double d : {r.t, r.x, r.y, r.z, r.roll, r.pitch, r.yaw, r.u, r.v, r.r, r.rudder, r.sail, r.heading_set}) {
      p = WriteDouble(p, d);
      *p++ = ',';
    }
    p = PutText(p, GuidanceModeName(r.mode));
    *p++ = ',';
    p = PutText(p, GuidanceActionName(r.action));
    *p++ = ',';
    // absent values (no clearance without an obstacle, no motion-capture fix yet, no maze cell)
    // are empty cells, not inf or -1.
    if (std::isfinite(r.clearance)) p = WriteDouble(p, r.clearance);
    for (double d : {r.sheet, r.wind_x, r.wind_y, r.awa, r.mocap_x, r.mocap_y, r.mocap_yaw}) {
      *p++ = ',';
      if (std::isfinite(d)) p = WriteDouble(p, d);
    }
    for (int cell : {r.cell_col, r.cell_row}) {
      *p++ = ',';
      if (cell >= 0) p = std::to_chars(p, p + 11, cell).ptr;
    }
    *p++ = '\n';
    used += static_cast<size_t>(p - start);
  }
  out.resize(used);
  return out;
}

std::string TrajectoryCsv(const Episode& e) {
  const std::string base = TrajectoryCsv(e.trajectory());
  const std::vector<size_t>& moving = e.moving_obstacles();
  if (moving.empty()) return base;
  const std::vector<double>& log = e.obstacle_log();
  const size_t per_row = 4 * moving.size();
  std::string out;
  out.reserve(base.size() + log.size() * (kMaxDoubleChars + 1) + 64 * moving.size());
  size_t line = 0, row = 0;
  for (size_t end = base.find('\n'); end != std::string::npos; end = base.find('\n', line)) {
    out.append(base, line, end - line);
    if (line == 0) {
      for (const size_t i : moving)
        for (const char* c : {"_x", "_y", "_vx", "_vy"}) out += ",obstacle" + std::to_string(i) + c;
    } else {
      char buf[kMaxDoubleChars];
      for (size_t k = 0; k < per_row; ++k) {
        out += ',';
        out.append(buf, WriteDouble(buf, log[row * per_row + k]));
      }
      ++row;
    }
    out += '\n';
    line = end + 1;
  }
  return out;
}

namespace {
// JSON has no infinity: an absent quantity (no obstacle, no clearance) is null.
nlohmann::ordered_json Finite(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }
}  // namespace

nlohmann::ordered_json EpisodeSummary(const Episode& e, uint64_t seed, const std::string& version) {
  nlohmann::ordered_json j;
  const EpisodeStats& s = e.stats();
  j["outcome"] = OutcomeName(e.outcome());
  j["seed"] = seed;
  j["time_s"] = e.time_s();
  j["min_clearance_m"] = Finite(s.min_clearance_m);
  j["path_length_m"] = s.path_length_m;
  j["heading_rms_deg"] = s.HeadingRms() * kRadToDeg;
  j["max_heel_deg"] = s.max_abs_roll_rad * kRadToDeg;
  const Eigen::Vector3d& p = e.state().p_world;
  j["final_position_m"] = {p.x(), p.y(), p.z()};
  j["steps"] = e.steps();
  if (e.outcome() == Outcome::kDiverged) j["diverged_reason"] = e.diverged_reason();
  j["tacksim_version"] = version;
  j["scene_name"] = e.scene().name;
  j["scene_sha256"] = SceneSha256(e.scene());
  return j;
}

}  // namespace tacksim
