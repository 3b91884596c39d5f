#include "render/renderer.h"
#include "base/error.h"
#include "render/recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace tacksim::render {
namespace {

PoolView Pool() {
  PoolView v;
  v.name = "test pool";
  v.blowers.push_back({{4.0, 10.2, 0.35}, -0.5 * M_PI, 0.6});
  ObstacleView o;
  o.center_m = {4.0, 5.0};
  o.size_m = {0.4, 0.4};
  v.obstacles.push_back(o);
  v.goal_m = {4.0, 9.5};
  for (double y = 0.5; y < 10; y += 1)
    for (double x = 0.5; x < 8; x += 1) v.wind.push_back({{x, y}, {0.0, -1.0 - 0.1 * y}});
  v.grid = {true, 11, 11, 2, true, 4, 4, 3, 3, 6, 6};
  BoatShape& b = v.boat;
  for (int i = 0; i < 9; ++i) {  // the testbed hull's planform, 0.465 m by 0.11 m
    const double x = -0.2325 + 0.465 * i / 8, s = 2 * x / 0.465, half = 0.055 * (1 - s * s);
    b.outline.emplace_back(x, half);
    if (half > 0) b.outline.emplace_back(x, -half);
  }
  b.mast_foot = {0.06, 0, 0.03};
  b.mast_height_m = 0.66;
  b.boom_length_m = 0.39;
  b.rudder_pivot = {-0.21, 0, -0.08};
  return v;
}

RenderOptions Plain(Camera c) {
  RenderOptions o;
  o.width = 640;
  o.height = 480;
  o.camera = c;
  o.hud = false;
  return o;
}

BoatFrame At(double x, double y, double yaw) {
  BoatFrame f;
  f.p_world = {x, y, 0.0};
  f.yaw_rad = yaw;
  f.rudder_rad = 0.3;
  f.boom_rad = 0.4;
  return f;
}

// the deck is drawn in one flat colour (0.98, 0.98, 0.96) and nothing else is.
cv::Mat DeckMask(const cv::Mat& bgr) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(244, 249, 249), cv::Scalar(246, 251, 251), mask);
  return mask;
}

TEST(RendererTest, AFrameHasItsSizeAndIsNotBlank) {
  for (const Camera c : {Camera::kTop, Camera::kOblique, Camera::kFollow}) {
    Renderer r(Pool(), Plain(c));
    const cv::Mat img = r.Draw(At(2, 3, 0.8), Trails{{{1, 1}, {1.5, 2}, {2, 3}}, {}});
    EXPECT_EQ(img.cols, 640);
    EXPECT_EQ(img.rows, 480);
    EXPECT_EQ(img.type(), CV_8UC3);
    cv::Scalar mean, dev;
    cv::meanStdDev(img, mean, dev);
    EXPECT_GT(dev[0] + dev[1] + dev[2], 30.0);  // water, walls, arrows, boat: not one colour
  }
}

TEST(RendererTest, OnTwoCoresLlvmpipeDrawsOnTheCallingThreadUnlessToldOtherwise) {
  const char* before = std::getenv("LP_NUM_THREADS");
  const std::string was = before ? before : "";
  Renderer r(Pool(), Plain(Camera::kTop));
  const char* after = std::getenv("LP_NUM_THREADS");
  if (before) {
    EXPECT_EQ(std::string(after), was);  // the user's value stands
  } else if (std::thread::hardware_concurrency() <= 2) {
    ASSERT_NE(after, nullptr);
    EXPECT_EQ(std::string(after), "0");
  } else {
    EXPECT_EQ(after, nullptr);
  }
}

TEST(RendererTest, TheBoatIsDrawnWhereTheCameraProjectsIt) {
  for (const Camera c : {Camera::kTop, Camera::kOblique, Camera::kFollow}) {
    for (const auto& [x, y, yaw] : {std::tuple{2.0, 3.0, 0.8}, {6.0, 7.5, 2.5}, {4.5, 2.0, -1.2}}) {
      // the oblique camera shows the whole pool: at 640 px its boat is a few pixels, so a larger image.
      RenderOptions o = Plain(c);
      if (c == Camera::kOblique) o.width = 1600, o.height = 1200;
      Renderer r(Pool(), o);
      const BoatFrame f = At(x, y, yaw);
      const cv::Mat mask = DeckMask(r.Draw(f, {}));
      const cv::Moments m = cv::moments(mask, true);
      ASSERT_GT(m.m00, 10) << "no deck pixels";
      const Eigen::Vector2d seen(m.m10 / m.m00, m.m01 / m.m00);
      // where the deck's centroid projects (deck at z = 0.03 in the default shape)
      Eigen::Vector2d expect = Eigen::Vector2d::Zero();
      const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const PoolView pool = Pool();
      for (const Eigen::Vector2d& q : pool.boat.outline)
        expect += r.Project(f.p_world + R * Eigen::Vector3d(q.x(), q.y(), pool.boat.deck_z_m));
      expect /= static_cast<double>(pool.boat.outline.size());
      // the sail hides part of the deck from the perspective cameras (the follow camera sees the boat
      // about 100 px long, the oblique one at this size 60–80 px).
      const double tol = c == Camera::kTop ? 3.0 : c == Camera::kOblique ? 10.0 : 8.0;
      EXPECT_LT((seen - expect).norm(), tol) << (c == Camera::kTop ? "top " : "oblique ") << x << "," << y
                                             << ": seen " << seen.transpose() << ", expected " << expect.transpose();
      // and no deck pixel lies outside the projected hull's bounding box (2 px of rasterising).
      Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
      for (const Eigen::Vector2d& q : pool.boat.outline) {
        const Eigen::Vector2d px = r.Project(f.p_world + R * Eigen::Vector3d(q.x(), q.y(), pool.boat.deck_z_m));
        lo = lo.cwiseMin(px);
        hi = hi.cwiseMax(px);
      }
      const cv::Rect box = cv::boundingRect(mask);
      EXPECT_GE(box.x, lo.x() - 2);
      EXPECT_GE(box.y, lo.y() - 2);
      EXPECT_LE(box.x + box.width, hi.x() + 2);
      EXPECT_LE(box.y + box.height, hi.y() + 2);
    }
  }
}

TEST(RendererTest, TheTopCameraMapsThePoolUprightAndToScale) {
  Renderer r(Pool(), Plain(Camera::kTop));
  const Eigen::Vector2d a = r.Project({0, 0, 0}), b = r.Project({8, 10, 0});
  EXPECT_LT(a.x(), b.x());  // +x to the right
  EXPECT_GT(a.y(), b.y());  // +y up the image
  EXPECT_NEAR((b.x() - a.x()) / 8.0, (a.y() - b.y()) / 10.0, 1e-9);  // square pixels
}

// pixels of exactly one flat colour (r, g, b in [0, 1]), give or take one level.
cv::Mat ColourMask(const cv::Mat& bgr, double r, double g, double b) {
  const auto level = [](double c) { return std::lround(255 * c); };
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(level(b) - 1, level(g) - 1, level(r) - 1), cv::Scalar(level(b) + 1, level(g) + 1, level(r) + 1), mask);
  return mask;
}

// the mask's pixels within `radius_px` of `at`.
int PixelsNear(const cv::Mat& mask, const Eigen::Vector2d& at, int radius_px) {
  const cv::Rect box(static_cast<int>(at.x()) - radius_px, static_cast<int>(at.y()) - radius_px, 2 * radius_px, 2 * radius_px);
  return cv::countNonZero(mask(box & cv::Rect(0, 0, mask.cols, mask.rows)));
}

TEST(RendererTest, AMovingObstacleIsDrawnWhereTheFrameHasItWithItsTrack) {
  PoolView pool = Pool();
  ObstacleView& o = pool.obstacles[0];  // starts at (4, 5): the pool has it there
  o.moves = true;
  o.route_m = {{4.0, 5.0}, {1.5, 7.0}};
  Renderer r(pool, Plain(Camera::kTop));
  BoatFrame f = At(6.0, 2.0, 0.8);
  f.obstacles_m = {{2.0, 7.0}};
  Trails trails;
  trails.obstacles = {{{4.0, 5.0}, {3.0, 6.0}, {2.0, 7.0}}};
  const cv::Mat img = r.Draw(f, trails);
  const cv::Mat top = ColourMask(img, 0.8, 0.45, 0.1), track = ColourMask(img, 0.85, 0.5, 0.05);
  const double px = r.Project({1, 0, 0}).x() - r.Project({0, 0, 0}).x();
  EXPECT_GT(PixelsNear(top, r.Project({2.0, 7.0, o.height_m}), static_cast<int>(0.25 * px)), 0.5 * 0.16 * px * px);
  EXPECT_EQ(PixelsNear(top, r.Project({4.0, 5.0, o.height_m}), static_cast<int>(0.25 * px)), 0);
  EXPECT_GT(PixelsNear(track, r.Project({3.0, 6.0, 0.0}), 4), 0);  // its track, half way
  // without the frame's place it stands where it starts; without the trail none is drawn
  const cv::Mat still = r.Draw(At(6.0, 2.0, 0.8), {});
  EXPECT_GT(PixelsNear(ColourMask(still, 0.8, 0.45, 0.1), r.Project({4.0, 5.0, o.height_m}), static_cast<int>(0.25 * px)), 0);
  EXPECT_EQ(cv::countNonZero(ColourMask(still, 0.85, 0.5, 0.05)), 0);
}

// the pixel rectangle the pool and its blowers' margin are drawn in, by the top camera.
cv::Rect2d DrawnPool(const Renderer& r, const PoolView& pool) {
  const Eigen::Vector2d a = r.Project({-0.45, -0.45, 0}), b = r.Project({pool.width_m + 0.45, pool.length_m + 0.75, 0});
  return {std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::abs(b.x() - a.x()), std::abs(b.y() - a.y())};
}

TEST(RendererTest, TheTopViewFillsItsDefaultFrameAndItsHudNeverCoversThePool) {
  const PoolView pool = Pool();
  PictureOptions a;  // --size auto, --hud on
  a.hud = "off";
  const RenderOptions off = RenderOptionsOf(a, pool);
  EXPECT_EQ(off.height, 1280);  // the pool's portrait shape, 1280 px on its long side
  EXPECT_EQ(off.width % 2, 0);
  {
    Renderer r(pool, off);
    const cv::Rect2d d = DrawnPool(r, pool);
    EXPECT_GE(d.area() / (off.width * off.height), 0.6) << d;  // issue 19: it was 39% at 1280x720
    EXPECT_TRUE(r.hud_rect().empty());
  }
  // with the HUD, at the default size and at a landscape one: its own band or column, inside the
  // image, clear of the pool.
  a.hud = "on";
  for (const std::string size : {"auto", "1280x720", "640x480", "800x1000"}) {
    a.size = size;
    const RenderOptions o = RenderOptionsOf(a, pool);
    Renderer r(pool, o);
    const cv::Rect2d d = DrawnPool(r, pool), h(r.hud_rect());
    EXPECT_FALSE(r.hud_rect().empty()) << size;
    EXPECT_LE(h.x + h.width, o.width) << size;
    EXPECT_LE(h.y + h.height, o.height) << size;
    EXPECT_LE((d & h).area(), 1e-9) << size << ": the HUD " << h << " covers the pool " << d;
    EXPECT_GE(d.x, -1e-6) << size;
    EXPECT_LE(d.x + d.width, o.width + 1e-6) << size;
    EXPECT_LE(d.y + d.height, o.height + 1e-6) << size;
    EXPECT_GT(r.pixels_per_m(), 0.0);
    // it draws, and the drawn frame has the size asked for.
    const cv::Mat img = r.Draw(At(2.0, 1.0, 0.8), {});
    EXPECT_EQ(img.cols, o.width);
    EXPECT_EQ(img.rows, o.height);
  }
  a.hud = "maybe";
  EXPECT_THROW(RenderOptionsOf(a, pool), InputError);
}

// issue 32: at a three-digit heading the HUD's line ran into the wind's key ("set 135 deg wind
// (m/s)"), and the still keyed none of the grid, the border, the fine block or the track.
TEST(RendererTest, TheHudsLinesAndKeysNeverMeetAndEveryDrawnElementIsKeyed) {
  PoolView pool = Pool();
  pool.start_m = {1.8, 0.8};
  pool.marks_m = {{3.0, 3.0}, {3.2, 3.1}};
  pool.marks_label = "removed by cleaning (2)";
  ObstacleView mover = pool.obstacles[0];
  mover.moves = true;
  mover.route_m = {{5.0, 5.0}, {6.0, 5.0}};
  pool.obstacles.push_back(mover);
  BoatFrame f = At(2.0, 1.0, 135.0 * M_PI / 180);
  f.t_s = 1234.56;
  f.speed_mps = 0.73;
  f.heading_set_rad = 135.0 * M_PI / 180;
  f.mode = "coarse";
  f.action = "approach";
  f.outcome = "goal_adjacent";
  const Trails trail{{{1.8, 0.8}, {2.0, 1.0}}, {{}, {{5.0, 5.0}, {5.5, 5.0}}}};
  for (const Camera camera : {Camera::kTop, Camera::kOblique})
    for (const std::string size : {"auto", "1280x720", "640x360", "800x1000"}) {
      PictureOptions a;
      a.size = size;
      a.camera = camera == Camera::kTop ? "top" : "oblique";
      const RenderOptions o = RenderOptionsOf(a, pool);
      Renderer r(pool, o);
      r.Draw(f, trail);
      const std::vector<cv::Rect>& boxes = r.hud_boxes();
      const std::string where = size + (camera == Camera::kTop ? " top" : " oblique");
      // six lines; the wind's label, bar and numbers; the metre (top camera); twelve entries: goal,
      // start, track, removed samples, maze cell, border, fine block, obstacle, moving obstacle,
      // its route, its track, blower.
      EXPECT_EQ(boxes.size(), 6u + 3u + (camera == Camera::kTop ? 1u : 0u) + 12u) << where << " hud " << r.hud_rect() << " last " << boxes.back();
      for (size_t i = 0; i < boxes.size(); ++i) {
        EXPECT_EQ(boxes[i] & r.hud_rect(), boxes[i]) << where << ": box " << i << " " << boxes[i] << " leaves the HUD";
        for (size_t j = 0; j < i; ++j)
          EXPECT_TRUE((boxes[i] & boxes[j]).empty()) << where << ": boxes " << j << " " << boxes[j] << " and " << i << " "
                                                     << boxes[i] << " meet";
      }
    }
  // the wind's key says "mean wind" when gusts move the wind the arrows do not show.
  PictureOptions a;
  Renderer calm(pool, RenderOptionsOf(a, pool));
  calm.Draw(f, trail);
  pool.gusts = true;
  Renderer gusty(pool, RenderOptionsOf(a, pool));
  gusty.Draw(f, trail);
  EXPECT_GT(gusty.hud_boxes()[6].width, calm.hud_boxes()[6].width + 20);
}

TEST(RendererTest, SupersamplingKeepsTheSizeAndSmoothsEdges) {
  RenderOptions o = Plain(Camera::kTop);
  Renderer plain(Pool(), o);
  o.supersample = 3;
  Renderer smooth(Pool(), o);
  const cv::Mat a = plain.Draw(At(2, 3, 0.8), {}), b = smooth.Draw(At(2, 3, 0.8), {});
  EXPECT_EQ(b.size(), a.size());
  // averaging down makes in-between colours: more distinct values along the edges.
  const auto distinct = [](const cv::Mat& m) {
    std::vector<int> seen(1 << 24, 0);
    int n = 0;
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x) {
        const cv::Vec3b p = m.at<cv::Vec3b>(y, x);
        int& s = seen[(p[0] << 16) | (p[1] << 8) | p[2]];
        n += s == 0;
        s = 1;
      }
    return n;
  };
  EXPECT_GT(distinct(b), distinct(a));
}

}  // namespace
}  // namespace tacksim::render
