#include "cli/drawn_track.h"

#include <cstdio>

#include "base/files.h"
#include "base/format.h"
#include "sim2real/compare.h"

namespace tacksim {

bool IsTacksimTrajectory(const std::string& header) {
  // sim/output.cpp writes these first, in this order; no capture export starts so.
  const std::string ours = "t,x,y,z,roll,pitch,yaw,";
  return header.compare(0, ours.size(), ours) == 0;
}

DrawnTrack ReadTrackToDraw(const std::string& path, const Scene& scene, const std::string& transform,
                           const std::string& body, bool raw) {
  const std::string text = ReadTextFile(path);
  const size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // past a UTF-8 byte-order mark
  const std::string header = text.substr(start, text.find_first_of("\r\n", start) - start);
  DrawnTrack d;
  const CaptureParams capture = ResolveCapture(&scene, transform, body);
  const std::string format = DetectFormat(text, path, capture);
  if (format == "plain" && (raw || IsTacksimTrajectory(header))) {
    d.track = RecordedTrackFromCsv(text, path);
    if (raw && !IsTacksimTrajectory(header)) d.note = path + ": drawn as read (--raw), not cleaned";
    return d;
  }
  CleaningOptions cleaning;
  cleaning.upwind_rad = scene.control.upwind_rad;
  const RealLog log = ImportLog(text, path, format, capture, cleaning);
  d.removed = log.removed;
  d.track.names = {"t", "x", "y", "yaw"};
  for (size_t i = 0; i < d.track.names.size(); ++i) d.track.col[d.track.names[i]] = static_cast<int>(i);
  for (const LogSample& q : log.Samples())
    d.track.rows.push_back({FormatDouble(q.t_s), FormatDouble(q.p_m.x()), FormatDouble(q.p_m.y()), FormatDouble(q.yaw_rad)});
  // (a take's poses need the capture's mapping: only a plain log can be drawn as read)
  d.note = path + (format == "plain" ? ": a plain log, " : ": a " + format + " take, ") +
           std::to_string(d.track.rows.size()) + " of " + std::to_string(log.report.rows) +
           " samples kept by the cleaning" + log.report.WhatWasRemoved() +
           (format == "plain" ? " (--raw draws it as read)" : "");
  return d;
}

}  // namespace tacksim
