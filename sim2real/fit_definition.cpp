#include "sim2real/fit_definition.h"

#include <cmath>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/format.h"

// what the fit fits and how it scores: the objective's terms, the scene keys and their paths, the
// overrides a point of the search sets, the --param flag, and the fitted scene file.
namespace tacksim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<FitTerm>& FitTerms() {
  static const std::vector<FitTerm> terms = {
      // window terms: each window's errors, from the log's own state at its start.
      {"end_position", true, 1.0, 1.0,
       "position error at the window's last sample, per metre (the pool is 8 m; a window of 5 s sails 2 m)"},
      {"end_heading", true, 45.0 * kDegToRad, 1.0, "heading error at the window's last sample, per 45° (the no-go zone's half)"},
      {"distance", true, 1.0, 0.0,
       "|distance sailed, sim - real| over the window, per metre (the end point mixes speed and heading: this is speed alone)"},
      {"surge", true, 0.05, 1.0,
       "surge speed over the window's first shoot_s at the real samples, per 0.05 m/s: positions to 0.01 m updated at "
       "about 2 Hz give about that over the 1 s it is taken across"},
      {"yaw_rate", true, 5.0 * kDegToRad, 1.0,
       "yaw rate over the first shoot_s, per 5 °/s: the compass's 0.01 rad steps and its lag over 1 s"},
      {"heel", true, 2.0 * kDegToRad, 1.0,
       "heel over the first shoot_s, per 2°: the heel sensor's scatter between neighbouring samples on a steady reach"},
      // distribution terms: the motion statistics of the long windows, sim against real.
      {"speed_median", false, 0.05, 1.0, "median 1 s speed, per 0.05 m/s"},
      {"speed_p25", false, 0.05, 1.0, "lower quartile of the 1 s speed, per 0.05 m/s (the slow tail)"},
      {"slow_share", false, 0.05, 1.0, "share of time below 0.15 m/s, per 5 points"},
      {"upwind_share", false, 0.05, 1.0, "share of time within 45° of upwind, per 5 points"},
      {"turns_90", false, 0.10, 1.0, "share of hard-rudder onsets turning 90° within 8 s, per 10 points (tens of onsets a log)"},
      {"reach_heel", false, 1.0 * kDegToRad, 1.0, "mean heel to leeward on reaches, per 1°"},
      {"irons_duration", false, 1.0, 1.0, "median stay within 30° of upwind, per second"},
      {"irons_speed", false, 0.05, 1.0, "median 1 s speed carried through those stays, per 0.05 m/s"},
  };
  return terms;
}

double FitOptions::Weight(const std::string& term) const {
  const auto it = weights.find(term);
  if (it != weights.end()) return it->second;
  for (const FitTerm& t : FitTerms())
    if (term == t.name) return t.default_weight;
  return 0.0;
}

std::vector<double> WindowTerms(const WindowResult& w) {
  const std::vector<FitTerm>& t = FitTerms();
  std::vector<double> v = {w.end_position_error_m / t[0].scale, w.end_heading_error_rad / t[1].scale,
                           std::abs(w.sim_distance_m - w.real_distance_m) / t[2].scale, kNaN, kNaN, kNaN};
  if (w.shoot.motion_samples) v[3] = w.shoot.surge_mps / t[3].scale, v[4] = w.shoot.yaw_rate_rps / t[4].scale;
  if (w.shoot.heel_samples) v[5] = w.shoot.heel_rad / t[5].scale;
  return v;
}


std::vector<std::string> PathOf(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.' || c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur = c == '[' ? "[" : "";
    } else if (c == ']') {
      parts.push_back(cur + "]");
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

const nlohmann::ordered_json* At(const nlohmann::ordered_json& j, const std::vector<std::string>& path, size_t upto) {
  const nlohmann::ordered_json* p = &j;
  for (size_t i = 0; i < upto && p; ++i) {
    const std::string& k = path[i];
    if (k.front() == '[') {
      // an index of digits, at most six (no list is longer); anything else names no element.
      const std::string digits = k.substr(1, k.size() - 2);
      const bool index = !digits.empty() && digits.size() <= 6 && digits.find_first_not_of("0123456789") == std::string::npos;
      const size_t n = index ? std::stoul(digits) : std::numeric_limits<size_t>::max();
      p = p->is_array() && n < p->size() ? &(*p)[n] : nullptr;
    } else {
      p = p->is_object() && p->contains(k) ? &(*p)[k] : nullptr;
    }
  }
  return p;
}

std::vector<std::string> Expand(const FitParameter& p, const Json& scene) {
  const size_t star = p.key.find("[*]");
  if (star == std::string::npos) {
    const std::vector<std::string> path = PathOf(p.key);
    const nlohmann::ordered_json* v = At(scene, path, path.size());
    if (!v || !v->is_number()) throw InputError("--param " + p.key + ": not a numeric key of the scene");
    return {p.key};
  }
  const std::vector<std::string> list_path = PathOf(p.key.substr(0, star));
  const nlohmann::ordered_json* list = At(scene, list_path, list_path.size());
  if (!list || !list->is_array() || list->empty())
    throw InputError("--param " + p.key + ": " + p.key.substr(0, star) + " is no list of the scene, or empty");
  std::vector<std::string> keys;
  for (size_t i = 0; i < list->size(); ++i) {
    std::string k = p.key;
    k.replace(star, 3, "[" + std::to_string(i) + "]");
    const std::vector<std::string> path = PathOf(k);
    const nlohmann::ordered_json* v = At(scene, path, path.size());
    if (!v || !v->is_number()) throw InputError("--param " + p.key + ": not a numeric key of the scene's list");
    keys.push_back(k);
  }
  return keys;
}

std::vector<SceneOverride> FitOverrides(const FitOptions& o, const std::vector<std::vector<std::string>>& keys,
                                        const std::vector<double>& x) {
  std::vector<SceneOverride> s = o.sets;
  if (!o.gusts) s.push_back({"wind.gusts.enabled", "false"});
  for (size_t i = 0; i < x.size(); ++i)
    for (const std::string& k : keys[i]) s.push_back({k, FormatDouble(x[i])});
  return s;
}

std::vector<double> ScaledToBounds(const std::vector<double>& u, const std::vector<FitParameter>& params) {
  std::vector<double> x(u.size());
  for (size_t i = 0; i < u.size(); ++i) x[i] = params[i].low + u[i] * (params[i].high - params[i].low);
  return x;
}

FitParameter ParseFitParameter(const std::string& text, const std::string& flag) {
  const size_t eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  FitParameter p;
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
    throw InputError(flag + " " + text + ": expected KEY=LOW:HIGH (e.g. wind.blowers[*].speed_mps=1.5:4)");
  p.key = text.substr(0, eq);
  // decimal numbers only, as a scene's (no hex, no inf or nan, no spaces).
  if (!ParseDecimal(text.substr(eq + 1, colon - eq - 1), &p.low) || !ParseDecimal(text.substr(colon + 1), &p.high))
    throw InputError(flag + " " + text + ": LOW and HIGH must be decimal numbers");
  if (!(p.low < p.high)) throw InputError(flag + " " + text + ": needs LOW < HIGH");
  return p;
}

std::string FittedYaml(const FitOptions& o, const Json& fit, const std::string& out_dir) {
  std::vector<double> x;
  std::vector<std::vector<std::string>> all_keys;  // each parameter's keys, as the fit expanded them
  for (const auto& p : fit["parameters"]) {
    x.push_back(p["fitted"].get<double>());
    all_keys.push_back(p["sets"].get<std::vector<std::string>>());
  }
  const Json scene = Json::parse(SceneToJson(LoadScene(o.scene, FitOverrides(o, all_keys, x))));
  // the fit's --set overrides belong to the scene it fitted: they are written too.
  std::vector<std::string> written;
  for (const SceneOverride& s : o.sets) written.push_back(s.key);
  for (const std::vector<std::string>& keys : all_keys) written.insert(written.end(), keys.begin(), keys.end());
  Json tree = Json::object();
  for (const std::string& k : written) {
    const std::vector<std::string> path = PathOf(k);
    // inside a list, the whole list (a scene file sets a list whole); else the value alone.
    size_t upto = path.size();
    for (size_t i = 0; i < path.size(); ++i)
      if (path[i].front() == '[') {
        upto = i;
        break;
      }
    Json* t = &tree;
    for (size_t i = 0; i + 1 < upto; ++i) t = &(*t)[path[i]];
    (*t)[path[upto - 1]] = *At(scene, path, upto);
  }
  std::string y = "# fitted by tacksim fit to " + std::to_string(o.logs.size()) + " log(s); fit.json has how.\n";
  if (!o.sets.empty()) {
    y += "# set, not fitted:";
    for (const SceneOverride& s : o.sets) y += " " + s.key + "=" + s.value;
    y += "\n";
  }
  y += "extends: " + fs::relative(fs::absolute(o.scene), fs::absolute(out_dir)).string() + "\n";
  for (const auto& [k, v] : tree.items()) y += k + ": " + v.dump() + "\n";
  return y;
}

}  // namespace tacksim
