#include "sim2real/mocap_log.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include <Eigen/Geometry>

#include "base/csv.h"
#include "base/error.h"
#include "models/param.h"
#include "sim2real/metrics.h"

namespace tacksim {
namespace {

bool Number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(*v);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// one row as read, before cleaning: pool-frame pose, or occluded.
struct Raw {
  double t = 0.0;
  bool occluded = false, zero = false;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  std::vector<double> values;  // the row's pose numbers, for spotting exact repeats
};

Eigen::Vector3d AxisOf(const std::string& a) {
  return (a[0] == '-' ? -1.0 : 1.0) * Eigen::Vector3d::Unit(a.back() - 'x');
}

// the capture's ground plane as seen from the pool: rows are the capture axes that become pool x
// and pool y (from pool_x and pool_y, or from the up axis: Y up → x, −z; Z up → x, y).
struct GroundMap {
  Eigen::Matrix<double, 2, 3> M;
  Eigen::Vector3d forward;  // the body's bow axis
};

GroundMap MapOf(const CaptureParams& cf, bool default_y_up) {
  std::string px = cf.pool_x, py = cf.pool_y;
  if (px == "auto") {
    const bool y_up = cf.up == "y" || (cf.up == "auto" && default_y_up);
    px = "x";
    py = y_up ? "-z" : "y";
  }
  GroundMap g;
  g.M.row(0) = AxisOf(px).transpose();
  g.M.row(1) = AxisOf(py).transpose();
  g.forward = AxisOf(cf.forward);
  return g;
}

// a tracked pose into the pool frame: position from the ground plane, heading from the body's bow axis.
void Place(const Eigen::Matrix3d& R, const Eigen::Vector3d& position, const GroundMap& g, double scale,
           const CaptureParams& cf, Raw* r) {
  const Eigen::Vector2d f = g.M * (R * g.forward);
  r->p = Eigen::Rotation2Dd(cf.rotation_rad) * (g.M * position * scale) + cf.offset_m;
  r->yaw = WrapAngle(std::atan2(f.y(), f.x()) + cf.rotation_rad);
  r->zero = std::all_of(r->values.begin(), r->values.end(), [](double x) { return x == 0.0; });
}

// the body to read among those a file holds: the one named, or the first.
std::string Choose(const std::vector<std::string>& bodies, const std::string& wanted, const std::string& where) {
  if (bodies.empty()) return {};
  if (wanted.empty()) return bodies[0];
  for (const std::string& b : bodies) {
    // Vicon names a segment "Subject:Segment"; either part, or the whole, selects it.
    const size_t colon = b.find(':');
    if (b == wanted || (colon != std::string::npos && (b.substr(0, colon) == wanted || b.substr(colon + 1) == wanted)))
      return b;
  }
  std::string list;
  for (const std::string& b : bodies) list += (list.empty() ? "" : ", ") + b;
  throw InputError(where + ": body '" + wanted + "' not in the file (it has " + list + ")");
}

Eigen::Matrix3d Euler(const std::string& order, const Eigen::Vector3d& deg_xyz) {
  // rotations about the named axes, applied in the order named (intrinsic): R = R_a·R_b·R_c.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (char ax : order) {
    const int i = ax == 'X' ? 0 : ax == 'Y' ? 1 : 2;
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i);
    R = R * Eigen::AngleAxisd(deg_xyz[i] * kDegToRad, axis).toRotationMatrix();
  }
  return R;
}

std::vector<Raw> ReadMotive(const std::vector<std::string>& lines, const std::string& path, const CaptureParams& cf,
                            CleaningReport* rep) {
  std::map<std::string, std::string> meta;
  const std::vector<std::string> m = CsvCells(lines[0]);
  for (size_t i = 0; i + 1 < m.size(); i += 2) meta[m[i]] = m[i + 1];
  const std::string rot_type = meta.count("Rotation Type") ? meta["Rotation Type"] : "Quaternion";
  const std::string units = Lower(meta.count("Length Units") ? meta["Length Units"] : "Meters");
  double scale = cf.scale;
  if (scale <= 0.0) {
    if (units.rfind("millimet", 0) == 0) scale = 0.001;
    else if (units.rfind("centimet", 0) == 0) scale = 0.01;
    else if (units.rfind("met", 0) == 0) scale = 1.0;
    else throw InputError(path + ":1: Length Units '" + units + "': expected Meters, Centimeters or Millimeters");
  }
  double rate = 0.0;
  if (meta.count("Export Frame Rate")) Number(meta["Export Frame Rate"], &rate);
  rep->source_rate_hz = rate;
  const GroundMap g = MapOf(cf, true);
  const bool quat = Lower(rot_type) == "quaternion";
  if (!quat && (rot_type.size() != 3 || rot_type.find_first_not_of("XYZ") != std::string::npos))
    throw InputError(path + ":1: Rotation Type '" + rot_type + "': expected Quaternion or an Euler order such as XYZ");
  // the column header: "Frame,Time (Seconds),X,Y,..."; above it the Type, Name and ID rows and the
  // row that says Rotation or Position.
  size_t h = 0;
  while (h < lines.size() && Lower(lines[h]).rfind("frame,time", 0) != 0) ++h;
  if (h == lines.size() || h == 0) throw InputError(path + ": no 'Frame,Time (Seconds),...' header row");
  const std::vector<std::string> kinds = CsvCells(lines[h - 1]), axes = CsvCells(lines[h]);
  std::vector<std::string> types, names;
  for (size_t k = 1; k + 1 < h; ++k) {
    const std::vector<std::string> c = CsvCells(lines[k]);
    if (c.size() > 1 && c[1] == "Type") types = c;
    if (c.size() > 1 && c[1] == "Name") names = c;
  }
  if (types.empty() && h >= 5) types = CsvCells(lines[h - 4]);  // rows without their labels
  if (names.empty() && h >= 4) names = CsvCells(lines[h - 3]);
  const auto rigid = [&](size_t k) { return k < types.size() && k < names.size() && types[k] == "Rigid Body"; };
  for (size_t k = 2; k < axes.size(); ++k)
    if (rigid(k) && std::find(rep->bodies.begin(), rep->bodies.end(), names[k]) == rep->bodies.end())
      rep->bodies.push_back(names[k]);
  if (rep->bodies.empty() && !cf.body.empty())
    throw InputError(path + ":" + std::to_string(h - 2) + ": body '" + cf.body + "': the file names no rigid body");
  rep->body = Choose(rep->bodies, cf.body, path + ":" + std::to_string(h - 2));
  std::vector<int> rot, pos;
  for (size_t k = 2; k < axes.size() && k < kinds.size(); ++k) {
    if (!rep->bodies.empty() && !(rigid(k) && names[k] == rep->body)) continue;
    if (kinds[k] == "Rotation" && rot.size() < (quat ? 4u : 3u)) rot.push_back(static_cast<int>(k));
    if (kinds[k] == "Position" && pos.size() < 3u) pos.push_back(static_cast<int>(k));
  }
  if (rot.size() != (quat ? 4u : 3u) || pos.size() != 3u)
    throw InputError(path + ":" + std::to_string(h) + ": no rigid body's Rotation and Position columns");
  std::vector<Raw> out;
  for (size_t li = h + 1; li < lines.size(); ++li) {
    const std::vector<std::string> c = CsvCells(lines[li]);
    if (c.size() == 1 && c[0].empty()) continue;
    ++rep->rows;
    Raw r;
    if (c.size() < 2 || !Number(c[1], &r.t))
      throw InputError(path + ":" + std::to_string(li + 1) + ": Time (Seconds): not a number");
    double v[7];
    bool all = true;
    const size_t nr = rot.size();
    for (size_t k = 0; k < nr + 3; ++k) {
      const int col = k < nr ? rot[k] : pos[k - nr];
      const bool ok = static_cast<size_t>(col) < c.size() && Number(c[static_cast<size_t>(col)], &v[k]);
      if (!ok && static_cast<size_t>(col) < c.size() && !c[static_cast<size_t>(col)].empty())
        throw InputError(path + ":" + std::to_string(li + 1) + ": column " + std::to_string(col + 1) + ": not a number: '" +
                         c[static_cast<size_t>(col)] + "'");
      all &= ok;
    }
    if (!all) {
      r.occluded = true;
      out.push_back(r);
      continue;
    }
    r.values.assign(v, v + nr + 3);
    const Eigen::Matrix3d R = quat ? Eigen::Quaterniond(v[3], v[0], v[1], v[2]).normalized().toRotationMatrix()
                                   : Euler(rot_type, {v[0], v[1], v[2]});
    Place(R, {v[nr], v[nr + 1], v[nr + 2]}, g, scale, cf, &r);
    out.push_back(r);
  }
  return out;
}

// Vicon Nexus CSV export: "Objects" (or "Segments"), the rate, the object's name row, the column
// header Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ and the units row (deg or rad; mm, cm or m). Z up;
// RX, RY, RZ are read as XYZ Euler angles.
std::vector<Raw> ReadVicon(const std::vector<std::string>& lines, const std::string& path, const CaptureParams& cf,
                           CleaningReport* rep) {
  if (lines.size() < 5) throw InputError(path + ": too short for a Vicon export (Objects, rate, name, header, units)");
  double rate = 0.0;
  if (!Number(CsvCells(lines[1])[0], &rate) || !(rate > 0.0)) throw InputError(path + ":2: expected the frame rate");
  rep->source_rate_hz = rate;
  size_t h = 2;
  while (h < lines.size() && lines[h].rfind("Frame,Sub Frame", 0) != 0) ++h;
  if (h + 1 >= lines.size()) throw InputError(path + ": no 'Frame,Sub Frame,RX,...' header row");
  const std::vector<std::string> head = CsvCells(lines[h]), units = CsvCells(lines[h + 1]);
  // the name row: each object's name stands above (or just before) its first column; its
  // channels are the first RX..TZ from there.
  std::vector<size_t> starts;
  if (h >= 3) {
    const std::vector<std::string> name_row = CsvCells(lines[h - 1]);
    for (size_t i = 0; i < name_row.size(); ++i)
      if (!name_row[i].empty()) {
        starts.push_back(i);
        rep->bodies.push_back(name_row[i]);
      }
  }
  rep->body = Choose(rep->bodies, cf.body, path + ":" + std::to_string(h));
  size_t first = 0;
  for (size_t b = 0; b < starts.size(); ++b)
    if (rep->bodies[b] == rep->body) first = starts[b];
  std::map<std::string, int> col;
  for (size_t i = first; i < head.size(); ++i)
    if (!col.count(head[i])) col[head[i]] = static_cast<int>(i);
  for (const char* need : {"RX", "RY", "RZ", "TX", "TY", "TZ"})
    if (!col.count(need))
      throw InputError(path + ":" + std::to_string(h + 1) + ": no column '" + need + "'" +
                       (rep->body.empty() ? "" : " for " + rep->body));
  const auto unit = [&](const char* c) {
    const size_t i = static_cast<size_t>(col[c]);
    return i < units.size() ? Lower(units[i]) : std::string();
  };
  const std::string au = unit("RX"), lu = unit("TX");
  const double ang = au == "rad" ? 1.0 : au == "deg" || au.empty() ? kDegToRad : 0.0;
  if (ang == 0.0) throw InputError(path + ":" + std::to_string(h + 2) + ": angle unit '" + au + "': expected deg or rad");
  double scale = cf.scale;
  if (scale <= 0.0) {
    scale = lu == "mm" || lu.empty() ? 0.001 : lu == "cm" ? 0.01 : lu == "m" ? 1.0 : 0.0;
    if (scale == 0.0) throw InputError(path + ":" + std::to_string(h + 2) + ": length unit '" + lu + "': expected mm, cm or m");
  }
  const GroundMap g = MapOf(cf, false);
  std::vector<Raw> out;
  for (size_t li = h + 2; li < lines.size(); ++li) {
    const std::vector<std::string> c = CsvCells(lines[li]);
    if (c.size() == 1 && c[0].empty()) continue;
    ++rep->rows;
    Raw r;
    double frame = 0.0, sub = 0.0;
    if (!Number(c[0], &frame)) throw InputError(path + ":" + std::to_string(li + 1) + ": Frame: not a number");
    if (c.size() > 1) Number(c[1], &sub);
    r.t = (frame - 1.0 + sub) / rate;
    double v[6];
    bool all = true;
    int k = 0;
    for (const char* name : {"RX", "RY", "RZ", "TX", "TY", "TZ"}) {
      const size_t i = static_cast<size_t>(col[name]);
      const bool ok = i < c.size() && Number(c[i], &v[k]);
      if (!ok && i < c.size() && !c[i].empty())
        throw InputError(path + ":" + std::to_string(li + 1) + ": " + name + ": not a number: '" + c[i] + "'");
      all &= ok;
      ++k;
    }
    if (!all) {
      r.occluded = true;
      out.push_back(r);
      continue;
    }
    r.values.assign(v, v + 6);
    Place(Euler("XYZ", Eigen::Vector3d(v[0], v[1], v[2]) * (ang / kDegToRad)), {v[3], v[4], v[5]}, g, scale, cf, &r);
    out.push_back(r);
  }
  return out;
}

std::vector<Raw> ReadPlain(const std::vector<std::string>& lines, const std::string& path, const CaptureParams& cf,
                           CleaningReport* rep) {
  const std::vector<std::string> head = CsvCells(lines[0]);
  std::map<std::string, int> col;
  for (size_t i = 0; i < head.size(); ++i) col[head[i]] = static_cast<int>(i);
  for (const char* need : {"t", "x", "y", "yaw"})
    if (!col.count(need)) throw InputError(path + ":1: no column '" + need + "' (a plain log needs t,x,y,yaw)");
  const double scale = cf.scale > 0.0 ? cf.scale : 1.0;
  const Eigen::Rotation2Dd turn(cf.rotation_rad);
  // a plain log's x and y are the capture's ground axes (its z is up); its yaw is the heading.
  const GroundMap g = MapOf(cf, false);
  if (g.M.col(2).any()) throw InputError(path + ": capture.pool_x/pool_y: a plain log has only x and y (z is up)");
  if (cf.forward != "x") throw InputError(path + ": capture.forward: a plain log's yaw is the heading already");
  if (!cf.body.empty()) throw InputError(path + ": capture.body: a plain log holds one body");
  const Eigen::Matrix2d M = g.M.leftCols<2>();
  std::vector<Raw> out;
  for (size_t li = 1; li < lines.size(); ++li) {
    const std::vector<std::string> c = CsvCells(lines[li]);
    if (c.size() == 1 && c[0].empty()) continue;
    ++rep->rows;
    Raw r;
    double v[4];
    bool all = true;
    int k = 0;
    for (const char* name : {"t", "x", "y", "yaw"}) {
      const size_t i = static_cast<size_t>(col[name]);
      const bool ok = i < c.size() && Number(c[i], &v[k]);
      if (!ok && i < c.size() && !c[i].empty())
        throw InputError(path + ":" + std::to_string(li + 1) + ": " + name + ": not a number: '" + c[i] + "'");
      if (!ok && k == 0) throw InputError(path + ":" + std::to_string(li + 1) + ": t: missing");
      all &= ok;
      ++k;
    }
    r.t = v[0];
    if (!all) {
      r.occluded = true;
      out.push_back(r);
      continue;
    }
    r.values = {v[1], v[2], v[3]};
    r.zero = v[1] == 0.0 && v[2] == 0.0 && v[3] == 0.0;
    const Eigen::Vector2d f = M * Eigen::Vector2d(std::cos(v[3]), std::sin(v[3]));
    r.p = turn * (scale * (M * Eigen::Vector2d(v[1], v[2]))) + cf.offset_m;
    r.yaw = WrapAngle(std::atan2(f.y(), f.x()) + cf.rotation_rad);
    out.push_back(r);
  }
  return out;
}

}  // namespace

std::string DetectFormat(const std::string& text, const std::string& path) {
  const std::vector<std::string> lines = CsvLines(text);
  if (lines.empty()) throw InputError(path + ": empty file");
  if (lines[0].rfind("Format Version,", 0) == 0) return "motive";
  const std::string first = CsvCells(lines[0])[0];
  if (first == "Objects" || first == "Segments") return "vicon";
  const std::vector<std::string> head = CsvCells(lines[0]);
  const auto has = [&](const char* n) { return std::find(head.begin(), head.end(), n) != head.end(); };
  if (has("t") && has("x") && has("y") && has("yaw")) return "plain";
  throw InputError(path + ":1: not a log this reads (Motive or Vicon CSV export, or plain CSV with t,x,y,yaw)");
}

RealLog ImportLog(const std::string& text, const std::string& path, const std::string& format, const CaptureParams& cf,
                  const CleaningOptions& o) {
  RealLog log;
  CleaningReport& rep = log.report;
  rep.format = format == "auto" ? DetectFormat(text, path) : format;
  const std::vector<std::string> lines = CsvLines(text);
  if (lines.empty()) throw InputError(path + ": empty file");
  std::vector<Raw> raw;
  if (rep.format == "motive") raw = ReadMotive(lines, path, cf, &rep);
  else if (rep.format == "vicon") raw = ReadVicon(lines, path, cf, &rep);
  else if (rep.format == "plain") raw = ReadPlain(lines, path, cf, &rep);
  else throw InputError("--format " + format + ": expected auto, motive, vicon or plain");

  // clean: every row removed is counted under its reason.
  std::vector<Raw> kept;
  std::vector<double> intervals;
  for (const Raw& r : raw) {
    if (r.occluded) {
      ++rep.occluded;
      continue;
    }
    if (r.zero) {
      ++rep.zero;
      continue;
    }
    if (!kept.empty() && (r.t <= kept.back().t || r.values == kept.back().values)) {
      ++rep.repeated;
      continue;
    }
    if (!kept.empty()) {
      const double dt = r.t - kept.back().t;
      if ((r.p - kept.back().p).norm() / dt > o.max_speed_mps) {
        ++rep.jumps;
        continue;
      }
      intervals.push_back(dt);
    }
    kept.push_back(r);
  }
  rep.kept = static_cast<long>(kept.size());
  if (kept.empty()) throw InputError(path + ": no usable rows (" + std::to_string(rep.rows) + " read)");
  double nominal = 1.0 / o.rate_hz;
  if (!intervals.empty()) {
    std::vector<double> s = intervals;
    std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
    nominal = s[s.size() / 2];
  }
  if (rep.source_rate_hz <= 0.0) rep.source_rate_hz = 1.0 / nominal;
  // segments at gaps longer than max_gap_s; each resampled at the fixed rate.
  size_t begin = 0;
  const auto close = [&](size_t end) {
    std::vector<double> t;
    std::vector<Eigen::Vector2d> p;
    std::vector<double> yaw;
    for (size_t i = begin; i < end; ++i) {
      t.push_back(kept[i].t);
      p.push_back(kept[i].p);
      yaw.push_back(kept[i].yaw);
    }
    const Track2 tr = Resample(t, p, yaw, 1.0 / o.rate_hz);
    LogSegment seg;
    seg.t0_s = t.front();
    seg.t1_s = t.back();
    for (size_t i = 0; i < tr.p_m.size(); ++i) seg.samples.push_back({tr.t0_s + i * tr.dt_s, tr.p_m[i], tr.yaw_rad[i]});
    log.segments.push_back(std::move(seg));
  };
  for (size_t i = 1; i < kept.size(); ++i) {
    const double gap = kept[i].t - kept[i - 1].t;
    if (gap > o.max_gap_s) {
      ++rep.gaps_split;
      close(i);
      begin = i;
    } else if (gap > 1.5 * nominal) {
      ++rep.gaps_filled;
      rep.filled_s += gap - nominal;
    }
  }
  close(kept.size());
  return log;
}

nlohmann::ordered_json CleaningReport::ToJson(const std::vector<LogSegment>& segments, const CleaningOptions& o) const {
  nlohmann::ordered_json segs = nlohmann::ordered_json::array();
  for (const LogSegment& s : segments) segs.push_back({{"t0_s", s.t0_s}, {"t1_s", s.t1_s}, {"samples", s.samples.size()}});
  return {{"format", format},
          {"rows", rows},
          {"removed", {{"occluded", occluded}, {"all_zero", zero}, {"repeated", repeated}, {"jumps", jumps}}},
          {"kept", kept},
          {"gaps_filled", gaps_filled},
          {"filled_s", filled_s},
          {"gaps_split", gaps_split},
          {"source_rate_hz", source_rate_hz},
          {"body", body},
          {"bodies", bodies},
          {"options", {{"max_gap_s", o.max_gap_s}, {"max_speed_mps", o.max_speed_mps}, {"rate_hz", o.rate_hz}}},
          {"segments", segs}};
}

}  // namespace tacksim
