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

namespace tacksim {
namespace {

bool Number(const std::string& s, double* v) { return ParseDecimal(s, v); }

// the cell of column `name` as a number: false when it is empty or missing, InputError when it is
// something else.
bool Cell(const std::vector<std::string>& c, size_t i, const std::string& name, const std::string& where, double* v) {
  if (i >= c.size() || c[i].empty()) return false;
  if (!Number(c[i], v)) throw InputError(where + ": " + name + ": not a number: " + Quoted(c[i]));
  return true;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// one row as read, before cleaning: pool-frame pose, or occluded.
struct Raw {
  int line = 0;  // in the file, for messages
  double t = 0.0;
  bool occluded = false, zero = false, bad_yaw = false;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  double roll = std::numeric_limits<double>::quiet_NaN();  // the heel, when the log has one
  std::vector<double> values;  // the row's pose numbers, for spotting an all-zero (lost) frame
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
  for (size_t i = 0; i < bodies.size() && i < 5; ++i) list += (list.empty() ? "" : ", ") + Quoted(bodies[i]);
  if (bodies.size() > 5) list += " and " + std::to_string(bodies.size() - 5) + " more";
  throw InputError(where + ": body " + Quoted(wanted) + " not in the file (it has " + list + ")");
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

std::vector<Raw> ReadMotive(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf,
                            CleaningReport* rep) {
  const auto at = [&](size_t i) { return Where(path, rows[i].line); };
  std::map<std::string, std::string> meta;
  const std::vector<std::string>& m = rows[0].cells;
  for (size_t i = 0; i + 1 < m.size(); i += 2) meta[m[i]] = m[i + 1];
  const std::string rot_type = meta.count("Rotation Type") ? meta["Rotation Type"] : "Quaternion";
  const std::string units = Lower(meta.count("Length Units") ? meta["Length Units"] : "Meters");
  double scale = cf.scale;
  if (scale <= 0.0) {
    if (units.rfind("millimet", 0) == 0) scale = 0.001;
    else if (units.rfind("centimet", 0) == 0) scale = 0.01;
    else if (units.rfind("met", 0) == 0) scale = 1.0;
    else throw InputError(at(0) + ": Length Units " + Quoted(units) + ": expected Meters, Centimeters or Millimeters");
  }
  double rate = 0.0;
  if (meta.count("Export Frame Rate")) Number(meta["Export Frame Rate"], &rate);
  rep->source_rate_hz = rate;
  const GroundMap g = MapOf(cf, true);
  const bool quat = Lower(rot_type) == "quaternion";
  if (!quat && (rot_type.size() != 3 || rot_type.find_first_not_of("XYZ") != std::string::npos))
    throw InputError(at(0) + ": Rotation Type " + Quoted(rot_type) + ": expected Quaternion or an Euler order such as XYZ");
  // the column header: "Frame,Time (Seconds),X,Y,..."; above it the Type, Name and ID rows and the
  // row that says Rotation or Position.
  const auto is_header = [](const std::vector<std::string>& c) {
    return c.size() > 1 && Lower(c[0]) == "frame" && Lower(c[1]).rfind("time", 0) == 0;
  };
  size_t h = 0;
  while (h < rows.size() && !is_header(rows[h].cells)) ++h;
  if (h == rows.size() || h == 0) throw InputError(path + ": no 'Frame,Time (Seconds),...' header row");
  const std::vector<std::string>&kinds = rows[h - 1].cells, &axes = rows[h].cells;
  std::vector<std::string> types, names;
  for (size_t k = 1; k + 1 < h; ++k) {
    const std::vector<std::string>& c = rows[k].cells;
    if (c.size() > 1 && c[1] == "Type") types = c;
    if (c.size() > 1 && c[1] == "Name") names = c;
  }
  if (types.empty() && h >= 4) types = rows[h - 4].cells;  // rows without their labels
  if (names.empty() && h >= 3) names = rows[h - 3].cells;
  const std::string name_row = at(h >= 3 ? h - 3 : 0);
  const auto rigid = [&](size_t k) { return k < types.size() && k < names.size() && types[k] == "Rigid Body"; };
  for (size_t k = 2; k < axes.size(); ++k)
    if (rigid(k) && std::find(rep->bodies.begin(), rep->bodies.end(), names[k]) == rep->bodies.end())
      rep->bodies.push_back(names[k]);
  if (rep->bodies.empty() && !cf.body.empty())
    throw InputError(name_row + ": body " + Quoted(cf.body) + ": the file names no rigid body");
  rep->body = Choose(rep->bodies, cf.body, name_row);
  std::vector<int> rot, pos;
  for (size_t k = 2; k < axes.size() && k < kinds.size(); ++k) {
    if (!rep->bodies.empty() && !(rigid(k) && names[k] == rep->body)) continue;
    if (kinds[k] == "Rotation" && rot.size() < (quat ? 4u : 3u)) rot.push_back(static_cast<int>(k));
    if (kinds[k] == "Position" && pos.size() < 3u) pos.push_back(static_cast<int>(k));
  }
  if (rot.size() != (quat ? 4u : 3u) || pos.size() != 3u)
    throw InputError(at(h) + ": no rigid body's Rotation and Position columns");
  std::vector<Raw> out;
  for (size_t li = h + 1; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (is_header(c)) {
      ++rep->headers;
      continue;
    }
    ++rep->rows;
    Raw r;
    r.line = rows[li].line;
    if (c.size() < 2 || !Number(c[1], &r.t)) throw InputError(at(li) + ": Time (Seconds): not a number");
    double v[7];
    bool all = true;
    const size_t nr = rot.size();
    for (size_t k = 0; k < nr + 3; ++k) {
      const int col = k < nr ? rot[k] : pos[k - nr];
      all &= Cell(c, static_cast<size_t>(col), "column " + std::to_string(col + 1), at(li), &v[k]);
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
std::vector<Raw> ReadVicon(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf,
                           CleaningReport* rep) {
  const auto at = [&](size_t i) { return Where(path, rows[i].line); };
  if (rows.size() < 5) throw InputError(path + ": too short for a Vicon export (Objects, rate, name, header, units)");
  double rate = 0.0;
  if (!Number(rows[1].cells[0], &rate) || !(rate > 0.0)) throw InputError(at(1) + ": expected the frame rate");
  rep->source_rate_hz = rate;
  const auto is_header = [](const std::vector<std::string>& c) {
    return c.size() > 1 && c[0] == "Frame" && c[1] == "Sub Frame";
  };
  size_t h = 2;
  while (h < rows.size() && !is_header(rows[h].cells)) ++h;
  if (h + 1 >= rows.size()) throw InputError(path + ": no 'Frame,Sub Frame,RX,...' header row");
  const std::vector<std::string>&head = rows[h].cells, &units = rows[h + 1].cells;
  // the name row: each object's name stands above (or just before) its first column; its
  // channels are the first RX..TZ from there.
  std::vector<size_t> starts;
  if (h >= 3) {
    const std::vector<std::string>& name_row = rows[h - 1].cells;
    for (size_t i = 0; i < name_row.size(); ++i)
      if (!name_row[i].empty()) {
        starts.push_back(i);
        rep->bodies.push_back(name_row[i]);
      }
  }
  rep->body = Choose(rep->bodies, cf.body, at(h - 1));
  size_t first = 0;
  for (size_t b = 0; b < starts.size(); ++b)
    if (rep->bodies[b] == rep->body) first = starts[b];
  std::map<std::string, int> col;
  for (size_t i = first; i < head.size(); ++i)
    if (!col.count(head[i])) col[head[i]] = static_cast<int>(i);
  for (const char* need : {"RX", "RY", "RZ", "TX", "TY", "TZ"})
    if (!col.count(need))
      throw InputError(at(h) + ": no column '" + need + "'" +
                       (rep->body.empty() ? "" : " for " + rep->body));
  const auto unit = [&](const char* c) {
    const size_t i = static_cast<size_t>(col[c]);
    return i < units.size() ? Lower(units[i]) : std::string();
  };
  const std::string au = unit("RX"), lu = unit("TX");
  const double ang = au == "rad" ? 1.0 : au == "deg" || au.empty() ? kDegToRad : 0.0;
  if (ang == 0.0) throw InputError(at(h + 1) + ": angle unit " + Quoted(au) + ": expected deg or rad");
  double scale = cf.scale;
  if (scale <= 0.0) {
    scale = lu == "mm" || lu.empty() ? 0.001 : lu == "cm" ? 0.01 : lu == "m" ? 1.0 : 0.0;
    if (scale == 0.0) throw InputError(at(h + 1) + ": length unit " + Quoted(lu) + ": expected mm, cm or m");
  }
  const GroundMap g = MapOf(cf, false);
  std::vector<Raw> out;
  for (size_t li = h + 2; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (is_header(c)) {
      ++rep->headers;
      continue;
    }
    ++rep->rows;
    Raw r;
    r.line = rows[li].line;
    double frame = 0.0, sub = 0.0;
    if (!Number(c[0], &frame)) throw InputError(at(li) + ": Frame: not a number");
    if (c.size() > 1) Number(c[1], &sub);
    r.t = (frame - 1.0 + sub) / rate;
    double v[6];
    bool all = true;
    int k = 0;
    for (const char* name : {"RX", "RY", "RZ", "TX", "TY", "TZ"}) {
      all &= Cell(c, static_cast<size_t>(col[name]), name, at(li), &v[k]);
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

std::map<std::string, size_t> ColumnsOf(const std::vector<std::string>& head) {
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < head.size(); ++i) col.emplace(head[i], i);
  return col;
}

bool CommandsOf(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf, double offset_s,
                LogCommands* out) {
  if (rows.empty()) return false;
  const std::map<std::string, size_t> col = ColumnsOf(rows[0].cells);
  for (const std::string* need : {&cf.columns.t, &cf.rudder.column, &cf.sheet.column})
    if (!col.count(*need)) return false;
  const size_t ti = col.at(cf.columns.t), ri = col.at(cf.rudder.column), si = col.at(cf.sheet.column);
  out->file = path;
  for (size_t li = 1; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (ti < c.size() && c[ti] == cf.columns.t) continue;  // a repeated header
    ++out->rows;
    const std::string where = Where(path, rows[li].line);
    double t = 0.0, r = 0.0, sh = 0.0;
    // every cell read (each checks its number), not only up to the first empty one
    const bool has_t = Cell(c, ti, cf.columns.t, where, &t), has_r = Cell(c, ri, cf.rudder.column, where, &r),
               has_sh = Cell(c, si, cf.sheet.column, where, &sh);
    const bool full = has_t && has_r && has_sh;
    t = t * cf.time_scale + offset_s;
    if (!full || (!out->t_s.empty() && t <= out->t_s.back())) {
      ++out->skipped;
      continue;
    }
    out->t_s.push_back(t);
    out->rudder_rad.push_back(cf.rudder.Map(r));
    out->sheet_rad.push_back(cf.sheet.Map(sh));
  }
  return true;
}

std::vector<Raw> ReadPlain(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf,
                           CleaningReport* rep) {
  const std::map<std::string, size_t> col = ColumnsOf(rows[0].cells);
  const bool pose_yaw = cf.heading == "pose";
  std::vector<std::string> need = {cf.columns.t, cf.columns.x, cf.columns.y};
  if (pose_yaw) need.push_back(cf.yaw.column);
  for (const std::string& n : need)
    if (!col.count(n))
      throw InputError(Where(path, rows[0].line) + ": no column '" + n + "' (capture.columns and capture.yaw name them)");
  const double scale = cf.scale > 0.0 ? cf.scale : 1.0;
  const Eigen::Rotation2Dd turn(cf.rotation_rad);
  // a plain log's x and y are the capture's ground axes (its z is up); its yaw is the heading.
  const GroundMap g = MapOf(cf, false);
  if (g.M.col(2).any()) throw InputError(path + ": capture.pool_x/pool_y: a plain log has only x and y (z is up)");
  if (cf.forward != "x") throw InputError(path + ": capture.forward: a plain log's yaw is the heading already");
  if (!cf.body.empty()) throw InputError(path + ": capture.body: a plain log holds one body");
  const Eigen::Matrix2d M = g.M.leftCols<2>();
  const size_t ti = col.at(cf.columns.t), xi = col.at(cf.columns.x), yi = col.at(cf.columns.y);
  const size_t wi = pose_yaw ? col.at(cf.yaw.column) : 0;
  // the heel is optional: a log without the column has none (a cell left empty, that row none).
  const bool has_roll_col = !cf.roll.column.empty() && col.count(cf.roll.column);
  const size_t ri = has_roll_col ? col.at(cf.roll.column) : 0;
  std::vector<Raw> out;
  for (size_t li = 1; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (ti < c.size() && c[ti] == cf.columns.t) {
      ++rep->headers;
      continue;
    }
    ++rep->rows;
    const std::string where = Where(path, rows[li].line);
    Raw r;
    r.line = rows[li].line;
    double t = 0.0, x = 0.0, y = 0.0, yaw = 0.0;
    if (!Cell(c, ti, cf.columns.t, where, &t)) throw InputError(where + ": " + cf.columns.t + ": missing");
    r.t = t * cf.time_scale;
    const bool has_x = Cell(c, xi, cf.columns.x, where, &x), has_y = Cell(c, yi, cf.columns.y, where, &y),
               has_yaw = !pose_yaw || Cell(c, wi, cf.yaw.column, where, &yaw);
    const bool all = has_x && has_y && has_yaw;
    if (!all) {
      r.occluded = true;
      out.push_back(r);
      continue;
    }
    r.zero = x == 0.0 && y == 0.0 && yaw == 0.0;
    const double heading = cf.yaw.Map(yaw);
    r.bad_yaw = std::abs(heading) > 2.0 * kPi;
    const Eigen::Vector2d f = M * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    r.p = turn * (scale * (M * Eigen::Vector2d(x, y))) + cf.offset_m;
    r.yaw = WrapAngle(std::atan2(f.y(), f.x()) + cf.rotation_rad);
    double roll = 0.0;
    if (has_roll_col && Cell(c, ri, cf.roll.column, where, &roll)) r.roll = cf.roll.Map(roll);
    out.push_back(r);
  }
  return out;
}

// the rows that may be samples (tracked, an angle for a heading, later than the last, and not at
// exactly its position: a frozen tracker repeats its last position to the last digit, while a
// separate compass may go on turning), each removed one counted under its reason.
std::vector<Raw> Candidates(const std::vector<Raw>& raw, CleaningReport* rep) {
  std::vector<Raw> out;
  for (const Raw& r : raw) {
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
std::vector<Raw> Consensus(const std::vector<Raw>& c, const CleaningOptions& o, bool yaw, CleaningReport* rep) {
  std::vector<Raw> kept;
  const long n = static_cast<long>(c.size()), k = o.neighbours;
  std::vector<double> xs, ys, ts, ds;
  for (long i = 0; i < n; ++i) {
    const Raw& r = c[static_cast<size_t>(i)];
    xs.clear(), ys.clear(), ts.clear(), ds.clear();
    for (long j = std::max(0L, i - k); j <= std::min(n - 1, i + k); ++j) {
      if (j == i) continue;
      const Raw& q = c[static_cast<size_t>(j)];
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
    if (ok) kept.push_back(r);
    else ++rep->jumps;
  }
  return kept;
}

// a step from `a` to `b` farther than max speed and jitter allow.
bool Impossible(const Raw& a, const Raw& b, const CleaningOptions& o) {
  return (b.p - a.p).norm() > o.jitter_m + o.max_speed_mps * (b.t - a.t);
}

// the kept samples cut into runs at steps no body could make (farther than max speed and jitter
// allow); a run shorter than min_run_s with such a step at both ends is the tracker following
// something else for a while, and goes (its samples counted in `jump_runs`).
std::vector<Raw> DropShortRuns(const std::vector<Raw>& k, const CleaningOptions& o, CleaningReport* rep) {

  std::vector<size_t> cuts = {0};
  for (size_t i = 1; i < k.size(); ++i)
    if (Impossible(k[i - 1], k[i], o)) cuts.push_back(i);
  cuts.push_back(k.size());
  std::vector<Raw> out;
  for (size_t r = 0; r + 1 < cuts.size(); ++r) {
    const size_t a = cuts[r], b = cuts[r + 1];
    const bool bounded = a > 0 && b < k.size();
    if (bounded && k[b - 1].t - k[a].t < o.min_run_s) {
      rep->jump_runs += static_cast<long>(b - a);
      continue;
    }
    out.insert(out.end(), k.begin() + static_cast<long>(a), k.begin() + static_cast<long>(b));
  }
  for (size_t i = 1; i < out.size(); ++i)
    if (Impossible(out[i - 1], out[i], o)) ++rep->steps;
  return out;
}

// capture.heading: course — the direction of travel over the second around each sample.
void HeadingFromCourse(std::vector<Raw>* kept) {
  std::vector<Raw>& k = *kept;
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

std::string DetectFormat(const std::string& text, const std::string& path, const CaptureParams& cf) {
  const std::vector<CsvRow> rows = ReadCsv(text, path);
  if (rows.empty()) throw InputError(path + ": empty file");
  const std::vector<std::string>& head = rows[0].cells;
  if (head[0] == "Format Version") return "motive";
  if (head[0] == "Objects" || head[0] == "Segments") return "vicon";
  const auto has = [&](const std::string& n) { return std::find(head.begin(), head.end(), n) != head.end(); };
  if (has(cf.columns.t) && has(cf.columns.x) && has(cf.columns.y)) return "plain";
  throw InputError(Where(path, rows[0].line) + ": not a log this reads (Motive or Vicon CSV export, or plain CSV with " +
                   cf.columns.t + "," + cf.columns.x + "," + cf.columns.y + " columns)");
}

bool ReadCommands(const std::string& text, const std::string& path, const CaptureParams& cf, double offset_s,
                  LogCommands* out) {
  return CommandsOf(ReadCsv(text, path), path, cf, offset_s, out);
}

RealLog ImportLog(const std::string& text, const std::string& path, const std::string& format, const CaptureParams& cf,
                  const CleaningOptions& o) {
  RealLog log;
  CleaningReport& rep = log.report;
  rep.format = format == "auto" ? DetectFormat(text, path, cf) : format;
  rep.heading = cf.heading;
  const std::vector<CsvRow> rows = ReadCsv(text, path);
  if (rows.empty()) throw InputError(path + ": empty file");
  std::vector<Raw> raw;
  if (rep.format == "motive") raw = ReadMotive(rows, path, cf, &rep);
  else if (rep.format == "vicon") raw = ReadVicon(rows, path, cf, &rep);
  else if (rep.format == "plain") raw = ReadPlain(rows, path, cf, &rep);
  else throw InputError("--format " + format + ": expected auto, motive, vicon or plain");
  if (rep.format == "plain") CommandsOf(rows, path, cf, 0.0, &log.commands);

  const bool course = cf.heading == "course";
  std::vector<Raw> kept = DropShortRuns(Consensus(Candidates(raw, &rep), o, !course, &rep), o, &rep);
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
