// trajectory.csv as written in one buffer (sim/output.cpp): every cell is FormatDouble's text of
// its field (the shortest that reads back to the same double), empty where a value is absent.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "base/format.h"
#include "sim/output.h"

namespace tacksim {
namespace {

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

TEST(TrajectoryCsvTest, EveryCellIsTheShortestTextOfItsFieldAndAbsentValuesAreEmpty) {
  const double awkward[] = {0.0, -0.0, 1.0 / 3.0, -2.2250738585072014e-308, 4.9406564584124654e-324,
                            1.7976931348623157e308, 123456789.123456789, -1e-7, 0.1 + 0.2,
                            std::numeric_limits<double>::infinity(), std::nan(""), -std::nan("")};
  std::vector<TrajectoryRow> rows;
  for (size_t i = 0; i < 200; ++i) {  // more rows than the buffer's first size holds
    const double v = awkward[i % 12], w = awkward[(i + 5) % 12];
    TrajectoryRow r{};
    r.t = v; r.x = w; r.y = -v; r.z = v * 0.5; r.roll = w; r.pitch = v; r.yaw = -w; r.u = v; r.v = w; r.r = v;
    r.rudder = w; r.sail = v; r.sheet = w; r.heading_set = v;
    r.mode = i % 2 ? GuidanceMode::kFine : GuidanceMode::kGoal;
    r.action = i % 3 ? GuidanceAction::kApproach : GuidanceAction::kNone;
    r.cell_col = i % 5 == 0 ? -1 : static_cast<int>(i);
    r.cell_row = i % 7 == 0 ? -1 : 2147483647;
    r.clearance = w; r.wind_x = v; r.wind_y = w; r.awa = -v; r.mocap_x = w; r.mocap_y = v; r.mocap_yaw = w;
    rows.push_back(r);
  }
  const std::string csv = TrajectoryCsv(rows);
  std::stringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  ASSERT_EQ(Cells(line).size(), 25u);
  const auto text = [](double d) { return FormatDouble(d); };
  const auto present = [](double d) { return std::isfinite(d) ? FormatDouble(d) : std::string(); };
  for (const TrajectoryRow& r : rows) {
    ASSERT_TRUE(std::getline(lines, line));
    const std::vector<std::string> want = {
        text(r.t), text(r.x), text(r.y), text(r.z), text(r.roll), text(r.pitch), text(r.yaw), text(r.u), text(r.v),
        text(r.r), text(r.rudder), text(r.sail), text(r.heading_set), GuidanceModeName(r.mode),
        GuidanceActionName(r.action), present(r.clearance), present(r.sheet), present(r.wind_x), present(r.wind_y),
        present(r.awa), present(r.mocap_x), present(r.mocap_y), present(r.mocap_yaw),
        r.cell_col >= 0 ? std::to_string(r.cell_col) : "", r.cell_row >= 0 ? std::to_string(r.cell_row) : ""};
    EXPECT_EQ(Cells(line), want) << line;
  }
  EXPECT_FALSE(std::getline(lines, line)) << "nothing after the last row";
  EXPECT_EQ(csv.back(), '\n');
}

}  // namespace
}  // namespace tacksim
