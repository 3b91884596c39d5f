#include "sim/output.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/scene_io.h"

namespace tacksim {

namespace fs = std::filesystem;

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows) {
  std::string out =
      "t,x,y,z,roll,pitch,yaw,u,v,r,rudder,sail,heading_set,mode,action,clearance,"
      "sheet,wind_x,wind_y,awa,mocap_x,mocap_y,mocap_yaw,cell_col,cell_row\n";
  out.reserve(rows.size() * 260);
  for (const TrajectoryRow& r : rows) {
    const double head[] = {r.t, r.x, r.y, r.z, r.roll, r.pitch, r.yaw, r.u, r.v, r.r, r.rudder, r.sail, r.heading_set};
    for (double d : head) out += FormatDouble(d) + ",";
    out += r.mode + "," + r.action + "," + FormatDouble(r.clearance);
    const double tail[] = {r.sheet, r.wind_x, r.wind_y, r.awa, r.mocap_x, r.mocap_y, r.mocap_yaw};
    for (double d : tail) out += "," + FormatDouble(d);
    out += "," + std::to_string(r.cell_col) + "," + std::to_string(r.cell_row) + "\n";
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

void OutputSet::Commit() {
  std::vector<fs::path> created_dirs, temps;
  const auto cleanup = [&] {
    std::error_code ec;
    for (const fs::path& t : temps) fs::remove(t, ec);
    for (auto it = created_dirs.rbegin(); it != created_dirs.rend(); ++it) fs::remove(*it, ec);
  };
  const std::string suffix = ".tmp" + std::to_string(::getpid());
  for (const auto& [path, content] : files_) {
    const fs::path target(path);
    const fs::path dir = target.parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::exists(dir, ec)) {
      // remember every level we make, so that a failure can take them away again.
      std::vector<fs::path> missing;
      for (fs::path d = dir; !d.empty() && !fs::exists(d, ec); d = d.parent_path()) missing.push_back(d);
      if (!fs::create_directories(dir, ec) && ec) {
        cleanup();
        throw InputError(dir.string() + ": cannot create directory: " + ec.message());
      }
      created_dirs.insert(created_dirs.end(), missing.rbegin(), missing.rend());
    }
    const fs::path temp = target.string() + suffix;
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (out) temps.push_back(temp);
    out << content;
    out.close();
    if (!out) {
      cleanup();
      throw InputError(target.string() + ": cannot write file");
    }
  }
  for (const auto& [path, content] : files_) {
    std::error_code ec;
    fs::rename(path + suffix, path, ec);
    if (ec) {
      cleanup();
      throw InputError(path + ": cannot write file: " + ec.message());
    }
  }
}

}  // namespace tacksim
