#include "sim/output.h"

#include <cmath>

#include "base/format.h"
#include "sim/scene_io.h"

namespace tacksim {

std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows) {
  std::string out =
      "t,x,y,z,roll,pitch,yaw,u,v,r,rudder,sail,heading_set,mode,action,clearance,"
      "sheet,wind_x,wind_y,awa,mocap_x,mocap_y,mocap_yaw,cell_col,cell_row\n";
  out.reserve(rows.size() * 260);
  for (const TrajectoryRow& r : rows) {
    const double head[] = {r.t, r.x, r.y, r.z, r.roll, r.pitch, r.yaw, r.u, r.v, r.r, r.rudder, r.sail, r.heading_set};
    for (double d : head) out += FormatDouble(d) + ",";
    out += std::string(GuidanceModeName(r.mode)) + "," + GuidanceActionName(r.action) + "," +
           (std::isfinite(r.clearance) ? FormatDouble(r.clearance) : std::string());
    const double tail[] = {r.sheet, r.wind_x, r.wind_y, r.awa, r.mocap_x, r.mocap_y, r.mocap_yaw};
    // absent values (no clearance without an obstacle, no motion-capture fix yet, no maze cell)
    // are empty cells, not inf or -1.
    for (double d : tail) out += "," + (std::isfinite(d) ? FormatDouble(d) : std::string());
    out += "," + (r.cell_col >= 0 ? std::to_string(r.cell_col) : std::string()) + "," +
           (r.cell_row >= 0 ? std::to_string(r.cell_row) : std::string()) + "\n";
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
