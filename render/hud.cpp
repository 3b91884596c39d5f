#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/draw_util.h"
#include "render/renderer.h"

// the text and keys drawn over a frame (the HUD), in OpenCV on the finished image.
namespace tacksim::render {

namespace {
// the HUD's lettering at the image's scale.
struct HudStyle {
  explicit HudStyle(const RenderOptions& o)
      : k(HudScale(o)), fs(0.55 * k), th(std::max(1, static_cast<int>(std::lround(1.5 * k)))),
        line_h(static_cast<int>(24 * k)), pad(static_cast<int>(12 * k)) {}
  void Text(cv::Mat& img, const std::string& l, int x, int y, double smaller = 1.0) const {
    cv::putText(img, l, {x, y}, cv::FONT_HERSHEY_SIMPLEX, smaller * fs, {30, 30, 30}, th, cv::LINE_AA);
  }
  double k, fs;
  int th, line_h, pad;
};
}  // namespace


void Renderer::DrawHud(cv::Mat& img, const BoatFrame& f) const {
  const HudStyle st(options_);
  const double k = st.k;
  const int line_h = st.line_h, pad = st.pad;
  char b[128];
  std::vector<std::string> lines;
  lines.push_back(pool_.name);
  std::snprintf(b, sizeof b, "t %.2f s", f.t_s);
  lines.push_back(b);
  if (std::isfinite(f.speed_mps)) std::snprintf(b, sizeof b, "speed %.2f m/s", f.speed_mps);
  else std::snprintf(b, sizeof b, "speed -");
  lines.push_back(b);
  lines.push_back("heading " + Deg(f.yaw_rad) + "   set " + Deg(f.heading_set_rad));
  lines.push_back("mode " + (f.mode.empty() ? std::string("-") : f.mode) + "   action " +
                  (f.action.empty() ? std::string("-") : f.action));
  lines.push_back("outcome " + (f.outcome.empty() ? std::string("running") : f.outcome));
  if (hud_rect_.empty()) {
    // the follow camera: a light panel at the top left, so that the text reads over anything.
    const cv::Rect panel(0, 0, std::min(img.cols, static_cast<int>(360 * k)),
                         std::min(img.rows, static_cast<int>(pad + line_h * static_cast<int>(lines.size()))));
    cv::Mat roi = img(panel);
    cv::addWeighted(roi, 0.35, cv::Mat(roi.size(), roi.type(), cv::Scalar(245, 245, 245)), 0.65, 0.0, roi);
    for (size_t i = 0; i < lines.size(); ++i) st.Text(img, lines[i], pad, pad + line_h * static_cast<int>(i + 1) - line_h / 4);
    return;
  }
  // the top and oblique views: the HUD's own band or column, never over the pool.
  const cv::Rect& r = hud_rect_;
  img(r).setTo(cv::Scalar(250, 250, 250));
  const bool band = r.width > r.height;
  const int rows = band ? 3 : static_cast<int>(lines.size());
  const int col_w = band ? static_cast<int>(290 * k) : r.width;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int c = static_cast<int>(i) / rows, row = static_cast<int>(i) % rows;
    st.Text(img, lines[i], r.x + pad + c * col_w, r.y + pad + line_h * (row + 1) - line_h / 4);
  }
  // the keys, after the text: beside it in a band, below it in a column.
  DrawKeys(img, band ? r.x + pad + 2 * col_w : r.x + pad,
           band ? r.y + pad : r.y + pad + line_h * static_cast<int>(lines.size()) + pad);
}

// the wind arrows' colour key (m/s) and, for the top camera, a 1 m scale bar, from (x, y) down.
void Renderer::DrawKeys(cv::Mat& img, int key_x, int key_y) const {
  const HudStyle st(options_);
  const double k = st.k;
  const int th = st.th, line_h = st.line_h, pad = st.pad;
  char b[32];
  const cv::Rect& r = hud_rect_;
  const int bar_w = std::max(40, std::min(static_cast<int>(220 * k), r.x + r.width - key_x - pad));
  if (options_.wind && !pool_.wind.empty()) {
    st.Text(img, "wind (m/s)", key_x, key_y + line_h - line_h / 4);
    key_y += line_h;
    const int bar_h = static_cast<int>(12 * k);
    for (int i = 0; i < bar_w; ++i) {
      const Eigen::Vector3d c = Speed(static_cast<double>(i) / std::max(1, bar_w - 1));
      cv::line(img, {key_x + i, key_y}, {key_x + i, key_y + bar_h}, cv::Scalar(255 * c.z(), 255 * c.y(), 255 * c.x()));
    }
    std::snprintf(b, sizeof b, "%.2f", wind_min_);
    st.Text(img, b, key_x, key_y + bar_h + line_h - line_h / 3, 0.8);
    std::snprintf(b, sizeof b, "%.2f", wind_max_);
    int base = 0;
    const cv::Size sz = cv::getTextSize(b, cv::FONT_HERSHEY_SIMPLEX, 0.8 * st.fs, th, &base);
    st.Text(img, b, key_x + bar_w - sz.width, key_y + bar_h + line_h - line_h / 3, 0.8);
    key_y += bar_h + line_h + pad / 2;
  }
  const int m_px = static_cast<int>(std::lround(pixels_per_m_));
  if (m_px > 4) {
    const int y = key_y + line_h / 2;
    cv::line(img, {key_x, y}, {key_x + m_px, y}, {30, 30, 30}, th + 1);
    for (int x : {key_x, key_x + m_px}) cv::line(img, {x, y - line_h / 4}, {x, y + line_h / 4}, {30, 30, 30}, th + 1);
    st.Text(img, "1 m", key_x + m_px + pad / 2, y + line_h / 4, 0.8);
  }
}

}  // namespace tacksim::render
