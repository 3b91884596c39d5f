#include "sim2real/mocap_log.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include <Eigen/Geometry>

#include "base/csv.h"
#include "base/error.h"
#include "base/format.h"
#include "base/quantile.h"
#include "models/param.h"
#include "sim2real/log_formats.h"

namespace tacksim {
namespace {

// the rows that may be samples (tracked, an angle for a heading, later than the last, and not at
// exactly its position: a frozen tracker repeats its last position to the last digit, while a
// separate compass may go on turning), each removed one counted under its reason.
std::vector<RawPose> Candidates(const std::vector<RawPose>& raw, CleaningReport* rep) {
  std::vector<RawPose> out;
  for (const RawPose& r : raw) {
    // no capture reaches 100 km, and no log is 30 years long: such numbers are not measurements
    const bool absurd = !std::isfinite(r.t) || std::abs(r.t) > kMaxLogTimeS ||
                        (!r.occluded && (!r.p.allFinite() || r.p.cwiseAbs().maxCoeff() > kMaxLogPositionM));
    if (absurd) {
      ++rep->absurd;
      if (!rep->first_absurd_line) rep->first_absurd_line = r.line;
    } else if (r.occluded) {
      ++rep->occluded;
    } else if (r.zero) {
      ++rep->zero;
    } else if (r.bad_yaw) {
      ++rep->out_of_range;
    } else if (!out.empty() && (r.t <= out.back().t || r.p == out.back().p)) {
      ++rep->repeated;
      if (r.t < out.back().t && !rep->first_backwards_line) rep->first_backwards_line = r.line;
    } else {
      out.push_back(r);
    }
  }
  return out;
}

// the upper middle value: an order statistic, so that a sample is held to one of its neighbours'
// positions, never to a midpoint between a good one and a jump (Median interpolates).
double MiddleValue(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// a sample is kept when it lies near the median of the candidates around it (up to `neighbours`
// on each side, within neighbour_s; a Hampel test): within jitter_m (and jitter_deg), plus what max speed (and yaw
// rate) allow for the time between it and their median time, which is not zero only at the log's
// ends. A run of tracking jumps shorter than `neighbours` cannot move the median, wherever it
// falls, the first sample included.
std::vector<RawPose> Consensus(const std::vector<RawPose>& c, const CleaningOptions& o, bool yaw, CleaningReport* rep,
                               std::vector<RemovedSample>* removed) {
  std::vector<RawPose> kept;
  const long n = static_cast<long>(c.size()), k = o.neighbours;
  std::vector<double> xs, ys, ts, ds;
  for (long i = 0; i < n; ++i) {
    const RawPose& r = c[static_cast<size_t>(i)];
    xs.clear(), ys.clear(), ts.clear(), ds.clear();
    for (long j = std::max(0L, i - k); j <= std::min(n - 1, i + k); ++j) {
      if (j == i) continue;
      const RawPose& q = c[static_cast<size_t>(j)];
      if (std::abs(q.t - r.t) > o.neighbour_s) continue;
      xs.push_back(q.p.x());
      ys.push_back(q.p.y());
      ts.push_back(q.t);
      ds.push_back(WrapAngle(q.yaw - r.yaw));
    }
    bool ok = true;
    if (!xs.empty()) {
      const double dt = std::abs(MiddleValue(ts) - r.t);
      ok = (Eigen::Vector2d(MiddleValue(xs), MiddleValue(ys)) - r.p).norm() <= o.jitter_m + o.max_speed_mps * dt &&
           (!yaw || std::abs(MiddleValue(ds)) <= (o.jitter_deg + o.max_yaw_rate_dps * dt) * kDegToRad);
    }
    if (ok) {
      kept.push_back(r);
    } else {
      ++rep->jumps;
      removed->push_back({r.t, r.p, "jump"});
    }
  }
  return kept;
}

// a step from `a` to `b` farther than max speed and jitter allow.
bool Impossible(const RawPose& a, const RawPose& b, const CleaningOptions& o) {
  return (b.p - a.p).norm() > o.jitter_m + o.max_speed_mps * (b.t - a.t);
}

// the kept samples cut into runs at steps no body could make (farther than max speed and jitter
// allow); a run shorter than min_run_s with such a step at both ends is the tracker following
// something else for a while, and goes (its samples counted in `jump_runs`).
std::vector<RawPose> DropShortRuns(const std::vector<RawPose>& k, const CleaningOptions& o, CleaningReport* rep,
                                   std::vector<RemovedSample>* removed) {
  std::vector<size_t> cuts = {0};
  for (size_t i = 1; i < k.size(); ++i)
    if (Impossible(k[i - 1], k[i], o)) cuts.push_back(i);
  cuts.push_back(k.size());
  std::vector<RawPose> out;
  for (size_t r = 0; r + 1 < cuts.size(); ++r) {
    const size_t a = cuts[r], b = cuts[r + 1];
    const bool bounded = a > 0 && b < k.size();
    if (bounded && k[b - 1].t - k[a].t < o.min_run_s) {
      rep->jump_runs += static_cast<long>(b - a);
      for (size_t i = a; i < b; ++i) removed->push_back({k[i].t, k[i].p, "short run"});
      continue;
    }
    out.insert(out.end(), k.begin() + static_cast<long>(a), k.begin() + static_cast<long>(b));
  }
  for (size_t i = 1; i < out.size(); ++i)
    if (Impossible(out[i - 1], out[i], o)) ++rep->steps;
  return out;
}

// capture.heading: course — the direction of travel over the second around each sample.
void HeadingFromCourse(std::vector<RawPose>* kept) {
  std::vector<RawPose>& k = *kept;
  size_t a = 0, b = 0;
  double last = 0.0;
  for (size_t i = 0; i < k.size(); ++i) {
    while (k[a].t < k[i].t - 0.5) ++a;
    while (b + 1 < k.size() && k[b + 1].t <= k[i].t + 0.5) ++b;
    const Eigen::Vector2d d = k[b].p - k[a].p;
    if (d.norm() > 0.02) last = std::atan2(d.y(), d.x());
    k[i].yaw = last;
  }
}

}  // namespace

double CleaningOptions::GapLimit(double median_s) const {
  return max_gap_s > 0.0 ? max_gap_s : std::max(0.5, 5.0 * median_s);
}

std::vector<LogSample> RealLog::Samples() const {
  std::vector<LogSample> all;
  for (const LogSegment& s : segments) all.insert(all.end(), s.samples.begin(), s.samples.end());
  return all;
}

namespace {

// the samples of `s` nearest t - half and t + half (indices), when they span at least 1.6 half.
bool Around(const std::vector<LogSample>& s, size_t i, double half, size_t* a, size_t* b) {
  size_t lo = i, hi = i;
  while (lo > 0 && s[lo - 1].t_s >= s[i].t_s - half - 1e-9) --lo;
  while (hi + 1 < s.size() && s[hi + 1].t_s <= s[i].t_s + half + 1e-9) ++hi;
  *a = lo, *b = hi;
  return s[hi].t_s - s[lo].t_s >= 1.6 * half;
}

double MeanOf(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(v.size());
}

}  // namespace

void RemoveOffsets(const CleaningOptions& o, bool compass, RealLog* log) {
  CleaningReport& rep = log->report;
  constexpr double kHalf = 0.5;                 // velocities over a second: the capture's ~2 Hz steps average out
  constexpr long kMinPerTack = 20;              // samples on each tack for an estimate
  const double fast = 0.2, moving = 0.15;       // m/s over the second
  const double straight = 5.0 * kDegToRad;      // the heading's change over it
  std::vector<double> course[2], heel[2];       // [0] starboard tack (wind over the starboard side), [1] port
  for (const LogSegment& seg : log->segments) {
    const std::vector<LogSample>& s = seg.samples;
    for (size_t i = 0; i < s.size(); ++i) {
      size_t a = 0, b = 0;
      if (!Around(s, i, kHalf, &a, &b)) continue;
      const Eigen::Vector2d d = s[b].p_m - s[a].p_m;
      const double speed = d.norm() / (s[b].t_s - s[a].t_s);
      const double off = WrapAngle(s[i].yaw_rad - o.upwind_rad);  // > 0: heading left of the wind, starboard tack
      const int tack = off > 0.0 ? 0 : 1;
      if (speed >= fast && std::abs(WrapAngle(s[b].yaw_rad - s[a].yaw_rad)) <= straight)
        course[tack].push_back(WrapAngle(std::atan2(d.y(), d.x()) - s[i].yaw_rad));
      const double from_wind = std::abs(off);
      if (std::isfinite(s[i].roll_rad) && speed >= moving && from_wind >= 30.0 * kDegToRad && from_wind <= 90.0 * kDegToRad)
        heel[tack].push_back(s[i].roll_rad);
    }
  }
  const auto both = [&](const std::vector<double>* v, long* n, std::string* why) {
    n[0] = static_cast<long>(v[0].size()), n[1] = static_cast<long>(v[1].size());
    if (n[0] >= kMinPerTack && n[1] >= kMinPerTack) return true;
    *why = "too few samples on " + std::string(n[0] < kMinPerTack ? "the starboard" : "the port") + " tack (" +
           std::to_string(std::min(n[0], n[1])) + " of the " + std::to_string(kMinPerTack) + " needed)";
    return false;
  };
  if (!compass) {
    rep.compass_why = "the heading is not a compass's (capture.heading course, or a capture system's pose)";
  } else if (both(course, rep.compass_samples, &rep.compass_why)) {
    // course − compass is the offset plus the leeway, which is to leeward: of the other sign on
    // the other tack. The medians' mean is the offset.
    rep.compass_offset_rad = 0.5 * (Median(course[0]) + Median(course[1]));
    for (LogSegment& seg : log->segments)
      for (LogSample& q : seg.samples) q.yaw_rad = WrapAngle(q.yaw_rad + rep.compass_offset_rad);
  }
  if (both(heel, rep.roll_samples, &rep.roll_why)) {
    // the heel is to leeward, of the other sign on the other tack: the means' mean is the sensor's offset.
    rep.roll_offset_rad = 0.5 * (MeanOf(heel[0]) + MeanOf(heel[1]));
    for (LogSegment& seg : log->segments)
      for (LogSample& q : seg.samples) q.roll_rad -= rep.roll_offset_rad;
  }
}

RealLog ImportLog(const std::string& text, const std::string& path, const std::string& format, const CaptureParams& cf,
                  const CleaningOptions& o) {
  RealLog log;
  CleaningReport& rep = log.report;
  rep.format = format == "auto" ? DetectFormat(text, path, cf) : format;
  rep.heading = cf.heading;
  const std::vector<CsvRow> rows = ReadCsv(text, path);
  if (rows.empty()) throw InputError(path + ": empty file");
  const std::vector<RawPose> raw = ReadRawPoses(rows, path, rep.format, cf, &rep);
  if (rep.format == "plain") CommandsOf(rows, path, cf, 0.0, &log.commands);

  const bool course = cf.heading == "course";
  std::vector<RawPose> kept =
      DropShortRuns(Consensus(Candidates(raw, &rep), o, !course, &rep, &log.removed), o, &rep, &log.removed);
  std::sort(log.removed.begin(), log.removed.end(),
            [](const RemovedSample& a, const RemovedSample& b) { return a.t_s < b.t_s; });
  rep.kept = static_cast<long>(kept.size());
  if (kept.empty()) throw InputError(path + ": no usable rows (" + std::to_string(rep.rows) + " read" + rep.WhatWasRemoved() + ")");
  if (course) HeadingFromCourse(&kept);
  std::vector<double> intervals;
  for (size_t i = 1; i < kept.size(); ++i) intervals.push_back(kept[i].t - kept[i - 1].t);
  rep.median_interval_s = intervals.empty() ? 0.0 : Median(intervals);
  // a rate from a clock rounded to its digits (39.99999999999943 Hz): kept to six significant digits.
  if (rep.source_rate_hz <= 0.0 && rep.median_interval_s > 0.0) {
    const double r = 1.0 / rep.median_interval_s, scale = std::pow(10.0, 5 - std::floor(std::log10(r)));
    rep.source_rate_hz = std::round(r * scale) / scale;
  }
  rep.max_gap_s = o.GapLimit(rep.median_interval_s);
  log.segments.emplace_back();
  for (size_t i = 0; i < kept.size(); ++i) {
    const double gap = i ? kept[i].t - kept[i - 1].t : 0.0;
    if (gap > rep.max_gap_s) {
      ++rep.gaps_split;
      log.segments.emplace_back();
    } else if (gap > 1.5 * rep.median_interval_s) {
      ++rep.gaps_bridged;
      rep.bridged_s += gap;
    }
    LogSegment& seg = log.segments.back();
    if (seg.samples.empty()) seg.t0_s = kept[i].t;
    seg.t1_s = kept[i].t;
    seg.samples.push_back({kept[i].t, kept[i].p, kept[i].yaw, kept[i].roll});
  }
  if (o.offsets) RemoveOffsets(o, rep.format == "plain" && !course, &log);
  return log;
}

std::string CleaningReport::WhatWasRemoved() const {
  std::string s;
  const std::pair<const char*, long> reasons[] = {{"occluded", occluded}, {"all zero", zero},
                                                  {"with a heading out of range", out_of_range},
                                                  {"repeated or back in time", repeated}, {"jumps", jumps},
                                                  {"in short runs between jumps", jump_runs}};
  if (absurd)
    s += "; " + std::to_string(absurd) + " absurd (a time over 1e9 s or a position over 100 km, not finite), the first at line " +
         std::to_string(first_absurd_line);
  for (const auto& [what, n] : reasons)
    if (n) s += "; " + std::to_string(n) + " " + what;
  if (first_backwards_line) s += "; time goes back at line " + std::to_string(first_backwards_line);
  return s;
}

nlohmann::ordered_json CleaningReport::ToJson(const std::vector<LogSegment>& segments, const CleaningOptions& o) const {
  nlohmann::ordered_json segs = nlohmann::ordered_json::array();
  for (const LogSegment& s : segments) segs.push_back({{"t0_s", s.t0_s}, {"t1_s", s.t1_s}, {"samples", s.samples.size()}});
  return {{"format", format},
          {"heading", heading},
          {"rows", rows},
          {"removed",
           {{"occluded", occluded},
            {"all_zero", zero},
            {"heading_out_of_range", out_of_range},
            {"absurd", absurd},
            {"repeated", repeated},
            {"jumps", jumps},
            {"jump_runs", jump_runs},
            {"repeated_headers", headers}}},
          {"kept", kept},
          {"impossible_steps_kept", steps},
          {"median_interval_s", median_interval_s},
          {"gaps_bridged", gaps_bridged},
          {"bridged_s", bridged_s},
          {"gaps_split", gaps_split},
          {"source_rate_hz", source_rate_hz},
          {"body", body},
          {"bodies", bodies},
          {"offsets",
           {{"compass_deg", std::isfinite(compass_offset_rad) ? nlohmann::ordered_json(compass_offset_rad * kRadToDeg)
                                                                : nlohmann::ordered_json()},
            {"compass_samples_starboard_port", {compass_samples[0], compass_samples[1]}},
            {"compass_not_estimated", compass_why},
            {"roll_deg", std::isfinite(roll_offset_rad) ? nlohmann::ordered_json(roll_offset_rad * kRadToDeg)
                                                        : nlohmann::ordered_json()},
            {"roll_samples_starboard_port", {roll_samples[0], roll_samples[1]}},
            {"roll_not_estimated", roll_why},
            {"estimated", o.offsets},
            {"upwind_deg", o.upwind_rad * kRadToDeg}}},
          {"options",
           {{"max_gap_s", max_gap_s},
            {"max_gap_rule", o.max_gap_s > 0.0 ? "--max-gap-s" : "max(0.5 s, 5 median intervals)"},
            {"max_speed_mps", o.max_speed_mps},
            {"max_yaw_rate_dps", o.max_yaw_rate_dps},
            {"jitter_m", o.jitter_m},
            {"jitter_deg", o.jitter_deg},
            {"neighbours", o.neighbours},
            {"neighbour_s", o.neighbour_s},
            {"min_run_s", o.min_run_s}}},
          {"segments", segs}};
}

}  // namespace tacksim
