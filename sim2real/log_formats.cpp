#include "sim2real/log_formats.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include "base/error.h"
#include "base/format.h"
#include "models/param.h"

// the log formats tacksim reads (Motive and Vicon CSV exports, plain CSV): rows to pool-frame
// poses, before any cleaning (mocap_log.cpp cleans them).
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
           const CaptureParams& cf, RawPose* r) {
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

std::vector<RawPose> ReadMotive(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf,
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
  std::vector<RawPose> out;
  for (size_t li = h + 1; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (is_header(c)) {
      ++rep->headers;
      continue;
    }
    ++rep->rows;
    RawPose r;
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
std::vector<RawPose> ReadVicon(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf,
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
  std::vector<RawPose> out;
  for (size_t li = h + 2; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (is_header(c)) {
      ++rep->headers;
      continue;
    }
    ++rep->rows;
    RawPose r;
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

std::vector<RawPose> ReadPlain(const std::vector<CsvRow>& rows, const std::string& path, const CaptureParams& cf,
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
  std::vector<RawPose> out;
  for (size_t li = 1; li < rows.size(); ++li) {
    const std::vector<std::string>& c = rows[li].cells;
    if (ti < c.size() && c[ti] == cf.columns.t) {
      ++rep->headers;
      continue;
    }
    ++rep->rows;
    const std::string where = Where(path, rows[li].line);
    RawPose r;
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
}}  // namespace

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

std::vector<RawPose> ReadRawPoses(const std::vector<CsvRow>& rows, const std::string& path, const std::string& format,
                                  const CaptureParams& cf, CleaningReport* rep) {
  if (format == "motive") return ReadMotive(rows, path, cf, rep);
  if (format == "vicon") return ReadVicon(rows, path, cf, rep);
  if (format == "plain") return ReadPlain(rows, path, cf, rep);
  throw InputError("--format " + format + ": expected auto, motive, vicon or plain");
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

}  // namespace tacksim
