#include "sim/polar.h"

#include <cmath>
#include <memory>

#include "sim/episode.h"
#include "base/format.h"

namespace tacksim {

std::vector<PolarPoint> RunPolar(const Scene& scene, const PolarOptions& o) {
  Scene s = scene;
  const Eigen::Vector3d dir = s.wind.ambient_mps.norm() > 1e-9 ? s.wind.ambient_mps.normalized()
                                                                : Eigen::Vector3d(0, -1, 0);
  s.wind.blowers.clear();
  s.wind.gusts.enabled = false;
  s.wind.ambient_mps = o.wind_speed_mps * dir;
  s.current = CurrentParams{};
  s.pool.walls = false;
  s.obstacles.clear();
  s.control.tack.enabled = false;  // the boat's steady state on a heading, not a helmsman's escape
  s.episode.timeout_s = o.settle_s + o.average_s;
  const double from_rad = std::atan2(-dir.y(), -dir.x());  // where the wind comes from

  std::vector<PolarPoint> out;
  const int n = static_cast<int>(std::floor(kPi / o.step_rad + 1e-9));
  for (int i = 0; i <= n; ++i) {
    PolarPoint pt;
    pt.twa_rad = std::min(i * o.step_rad, kPi);
    const double heading = WrapAngle(from_rad - pt.twa_rad);
    s.start.heading_rad = heading;
    s.start.speed_mps = o.start_speed_mps;
    Episode e(s, o.seed, std::make_unique<HoldHeading>(heading), o.settle_s);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d upwind(std::cos(from_rad), std::sin(from_rad));
    long samples = 0;
    while (!e.done()) {
      e.Step();
      if (e.time_s() < o.settle_s - 1e-9 || e.done()) continue;
      const BoatState& b = e.state();
      pt.speed_mps += b.v_world.head<2>().dot(along);
      pt.vmg_mps += b.v_world.head<2>().dot(upwind);
      pt.heel_rad += std::abs(b.roll_rad);
      pt.leeway_rad += std::atan2(b.v_body.y(), std::max(std::abs(b.v_body.x()), 1e-6));
      pt.rudder_rad += e.rudder_rad();
      pt.boom_rad += std::abs(e.boom_rad());
      ++samples;
    }
    if (samples > 0) {
      for (double* v : {&pt.speed_mps, &pt.vmg_mps, &pt.heel_rad, &pt.leeway_rad, &pt.rudder_rad, &pt.boom_rad})
        *v /= static_cast<double>(samples);
    }
    pt.heading_rms_rad = e.stats().HeadingRms();
    // a point runs its settling and averaging time out: that is "ok"; anything else (a wall, a
    // diverged state) marks a point not to trust.
    pt.outcome = e.outcome() == Outcome::kTimeout ? "ok" : OutcomeName(e.outcome());
    out.push_back(pt);
  }
  return out;
}

std::string PolarCsv(const std::vector<PolarPoint>& points) {
  std::string s = "twa_deg,speed_mps,heel_deg,leeway_deg,vmg_mps,rudder_deg,boom_deg,heading_rms_deg,outcome\n";
  for (const PolarPoint& p : points) {
    // the angle on its grid as written (i · step in degrees, not 14.999999999999998).
    const double v[] = {std::round(p.twa_rad * kRadToDeg * 1e9) / 1e9, p.speed_mps, p.heel_rad * kRadToDeg, p.leeway_rad * kRadToDeg,
                        p.vmg_mps, p.rudder_rad * kRadToDeg, p.boom_rad * kRadToDeg, p.heading_rms_rad * kRadToDeg};
    for (double d : v) s += FormatDouble(d) + ",";
    s += p.outcome + "\n";
  }
  return s;
}

}  // namespace tacksim
