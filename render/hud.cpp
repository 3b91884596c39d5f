#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/draw_util.h"
#include "render/renderer.h"

// the text and keys drawn over a frame (the HUD), in OpenCV on the finished image. Every item is
// placed in a box measured before it is drawn, and no two boxes meet: text columns are as wide as
// their widest possible line (a three-digit heading, the longest outcome), not a fixed width.
namespace tacksim::render {

namespace {

// the HUD's lettering at the image's scale.
struct HudStyle {
  explicit HudStyle(const RenderOptions& o)
      : k(HudScale(o)), fs(0.55 * k), th(std::max(1, static_cast<int>(std::lround(1.5 * k)))),
        line_h(static_cast<int>(24 * k)), pad(static_cast<int>(12 * k)) {}
  // nothing drawn without an image: the layout is only measured.
  void Text(cv::Mat* img, const std::string& l, int x, int y, double smaller = 1.0) const {
    if (img) cv::putText(*img, l, {x, y}, cv::FONT_HERSHEY_SIMPLEX, smaller * fs, {30, 30, 30}, th, cv::LINE_AA);
  }
  int Width(const std::string& l, double smaller = 1.0) const {
    int base = 0;
    return cv::getTextSize(l, cv::FONT_HERSHEY_SIMPLEX, smaller * fs, th, &base).width;
  }
  double k, fs;
  int th, line_h, pad;
};

// an RGB colour of the 3-D drawing (0-1), as OpenCV's BGR; `a` blends it over the water.
cv::Scalar Bgr(double r, double g, double b, double a = 1.0) {
  const double water[3] = {0.62, 0.79, 0.92};
  const auto mix = [&](double c, double w) { return 255.0 * (a * c + (1.0 - a) * w); };
  return cv::Scalar(mix(b, water[2]), mix(g, water[1]), mix(r, water[0]));
}

// one entry of the key: a small picture of a drawn element and its words.
enum class Swatch { kLine, kThickLine, kShade, kCircle, kSquare, kBlock, kCross, kArrow };
struct KeyEntry {
  Swatch swatch;
  cv::Scalar colour;
  std::string words;
};

constexpr double kKeyText = 0.8;  // the key's words, smaller than the HUD's lines

void DrawSwatch(cv::Mat& img, const KeyEntry& e, const cv::Rect& r, int th) {
  const cv::Point c(r.x + r.width / 2, r.y + r.height / 2);
  const int h = r.height / 2;
  switch (e.swatch) {
    case Swatch::kLine: cv::line(img, {r.x, c.y}, {r.x + r.width, c.y}, e.colour, th, cv::LINE_AA); break;
    case Swatch::kThickLine: cv::line(img, {r.x, c.y}, {r.x + r.width, c.y}, e.colour, 2 * th + 1, cv::LINE_AA); break;
    case Swatch::kShade:
      cv::rectangle(img, r, e.colour, cv::FILLED);
      cv::rectangle(img, r, Bgr(0.25, 0.4, 0.6, 0.45), 1);
      break;
    case Swatch::kCircle: cv::circle(img, c, h, e.colour, th + 1, cv::LINE_AA); break;
    case Swatch::kSquare: cv::rectangle(img, {c.x - h, c.y - h}, {c.x + h, c.y + h}, e.colour, th + 1, cv::LINE_AA); break;
    case Swatch::kBlock: cv::rectangle(img, {c.x - h, c.y - h}, {c.x + h, c.y + h}, e.colour, cv::FILLED); break;
    case Swatch::kCross:
      cv::line(img, {c.x - h, c.y - h}, {c.x + h, c.y + h}, e.colour, th + 1, cv::LINE_AA);
      cv::line(img, {c.x - h, c.y + h}, {c.x + h, c.y - h}, e.colour, th + 1, cv::LINE_AA);
      break;
    case Swatch::kArrow: cv::arrowedLine(img, {r.x, c.y}, {r.x + r.width, c.y}, e.colour, th + 1, cv::LINE_AA, 0, 0.4); break;
  }
}

}  // namespace

std::vector<std::string> Renderer::HudLines(const BoatFrame& f) const {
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
  return lines;
}

bool Renderer::DrawHud(cv::Mat* img, const BoatFrame& f) {
  const HudStyle st(options_);
  const int line_h = st.line_h, pad = st.pad;
  const std::vector<std::string> lines = HudLines(f);
  hud_boxes_.clear();
  const auto text_box = [&](const std::string& l, int x, int row_y, double smaller = 1.0) {
    // row_y: the top of a line_h-high row; the text's baseline sits a quarter line above its foot.
    hud_boxes_.push_back(cv::Rect(x, row_y, st.Width(l, smaller), line_h));
    st.Text(img, l, x, row_y + line_h - line_h / 4, smaller);
  };
  if (hud_rect_.empty()) {
    // the follow camera: a light panel at the top left, so that the text reads over anything.
    int w = 0;
    for (const std::string& l : lines) w = std::max(w, st.Width(l));
    const cv::Rect panel(0, 0, std::min(options_.width, w + 2 * pad),
                         std::min(options_.height, static_cast<int>(pad + line_h * static_cast<int>(lines.size()))));
    if (img) {
      cv::Mat roi = (*img)(panel);
      cv::addWeighted(roi, 0.35, cv::Mat(roi.size(), roi.type(), cv::Scalar(245, 245, 245)), 0.65, 0.0, roi);
    }
    for (size_t i = 0; i < lines.size(); ++i) text_box(lines[i], pad, pad / 2 + line_h * static_cast<int>(i));
    return true;
  }
  // the top and oblique views: the HUD's own band or column, never over the pool.
  const cv::Rect& r = hud_rect_;
  if (img) (*img)(r).setTo(cv::Scalar(250, 250, 250));
  const bool band = r.width > r.height;
  // a band holds columns of `rows` lines; a column holds everything one under the other.
  // (as many as the default band holds; a narrow image's band is made taller, FitBand, and its
  // keys wrap into stripes of such columns under the text)
  const int rows = band ? std::max(1, (static_cast<int>(std::lround(kHudBandPx * HudScale(options_))) - pad) / line_h)
                        : 1 << 20;
  // each text column as wide as the widest line it may ever hold (the worst case of each field),
  // so that a column does not move, nor run into the next, as the numbers change.
  const std::vector<std::string> widest = {pool_.name, "t 99999.99 s", "speed 9.99 m/s",
                                           "heading 359 deg   set 359 deg", "mode coarse   action approach",
                                           "outcome goal_adjacent"};
  int x = r.x + pad, y = r.y + pad / 2, col_w = 0, row = 0;
  const auto next_row = [&](int w) {
    col_w = std::max(col_w, w);
    if (++row >= rows) {
      x += col_w + 2 * pad;
      y = r.y + pad / 2;
      row = 0;
      col_w = 0;
    } else {
      y += line_h;
    }
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const int w = std::max(st.Width(lines[i]), st.Width(widest[i]));
    text_box(lines[i], x, y);
    next_row(w);
  }
  if (x > r.x + r.width) return false;
  if (band && row > 0) {  // the keys start a column of their own
    x += col_w + 2 * pad;
    y = r.y + pad / 2;
  }
  if (!band) y += pad;
  const int text_bottom = r.y + pad / 2 + std::min(rows, static_cast<int>(lines.size())) * line_h;
  return DrawKeys(img, &x, &y, band ? rows : 1 << 20, text_bottom);
}

int Renderer::FitBand(int band_px) {
  const int line_h = static_cast<int>(24 * HudScale(options_));
  // the widest a frame's lines get, and every key entry there may be
  BoatFrame worst;
  worst.t_s = 99999.99;  // runs are at most 36,000 s
  worst.speed_mps = 9.99;
  worst.yaw_rad = worst.heading_set_rad = 6.27;
  worst.mode = "coarse";
  worst.action = "approach";
  worst.outcome = "goal_adjacent";
  const bool trail = trail_drawn_, obstacle_trail = obstacle_trail_drawn_;
  trail_drawn_ = obstacle_trail_drawn_ = true;
  for (;;) {
    hud_rect_ = cv::Rect(0, 0, options_.width, band_px);
    if (DrawHud(nullptr, worst) || band_px + line_h > options_.height / 2) break;
    band_px += line_h;
  }
  trail_drawn_ = trail;
  obstacle_trail_drawn_ = obstacle_trail;
  hud_boxes_.clear();
  return band_px;
}

// the keys: the wind arrows' colour scale (m/s; "mean wind" when gusts move it), the 1 m scale
// bar of the top camera, and an entry for every other element the picture draws. In a band they
// go in columns of `rows` beside the text, and a column that would pass the band's right edge
// starts a new stripe of columns under the others (FitBand makes the band tall enough); in a
// column, one under the other.
bool Renderer::DrawKeys(cv::Mat* img, int* key_x, int* key_y, int rows, int text_bottom) {
  const HudStyle st(options_);
  const double k = st.k;
  const int th = st.th, line_h = st.line_h, pad = st.pad;
  const cv::Rect& r = hud_rect_;
  const bool beside = rows < (1 << 20);
  int x = *key_x, y = *key_y;
  // a band's stripe: where its columns start, and the lowest any of them reached
  int top = y, bottom = beside ? text_bottom : y;
  const auto place = [&](int w, int h) {  // room for a w x h column at (x, top) or a new stripe
    if (beside && x + w > r.x + r.width - pad / 2 && x > r.x + pad) {
      x = r.x + pad;
      top = y = bottom + pad / 2;
    }
    bottom = std::max(bottom, top + h);
  };
  char b[64];
  // the wind's scale and the metre, stacked in a column of their own
  const std::string label = pool_.gusts ? "mean wind (m/s)" : "wind (m/s)";
  const bool wind = options_.wind && !pool_.wind.empty();
  const int m_px = static_cast<int>(std::lround(pixels_per_m_));
  const int bar_w = static_cast<int>(200 * k), bar_h = static_cast<int>(10 * k);
  const int metre_w = m_px + pad / 2 + st.Width("1 m", kKeyText);
  const int scales_w = std::max(wind ? std::max(bar_w, st.Width(label)) : 0, m_px > 4 ? metre_w : 0);
  if (scales_w > 0) {
    place(scales_w, (wind ? line_h + bar_h + line_h - line_h / 4 : 0) + (m_px > 4 ? line_h : 0));
    y = top;
  }
  if (wind) {
    hud_boxes_.push_back(cv::Rect(x, y, st.Width(label), line_h));
    st.Text(img, label, x, y + line_h - line_h / 4);
    y += line_h;
    for (int i = 0; img && i < bar_w; ++i) {
      const Eigen::Vector3d c = Speed(static_cast<double>(i) / std::max(1, bar_w - 1));
      cv::line(*img, {x + i, y}, {x + i, y + bar_h}, cv::Scalar(255 * c.z(), 255 * c.y(), 255 * c.x()));
    }
    hud_boxes_.push_back(cv::Rect(x, y, bar_w, bar_h));
    y += bar_h;
    std::snprintf(b, sizeof b, "%.2f", wind_min_);
    st.Text(img, b, x, y + line_h - line_h / 3, kKeyText);
    std::snprintf(b, sizeof b, "%.2f", wind_max_);
    st.Text(img, b, x + bar_w - st.Width(b, kKeyText), y + line_h - line_h / 3, kKeyText);
    hud_boxes_.push_back(cv::Rect(x, y, bar_w, line_h - line_h / 4));
    y += line_h - line_h / 4;
  }
  if (m_px > 4) {
    const int mid = y + line_h / 2;
    if (img) {
      cv::line(*img, {x, mid}, {x + m_px, mid}, {30, 30, 30}, th + 1);
      for (int e : {x, x + m_px}) cv::line(*img, {e, mid - line_h / 4}, {e, mid + line_h / 4}, {30, 30, 30}, th + 1);
    }
    st.Text(img, "1 m", x + m_px + pad / 2, mid + line_h / 4, kKeyText);
    hud_boxes_.push_back(cv::Rect(x, mid - line_h / 4, metre_w, line_h / 2 + 1));
    y += line_h;
  }
  // the elements
  std::vector<KeyEntry> entries;
  entries.push_back({Swatch::kCircle, Bgr(0.05, 0.6, 0.15), "goal"});
  if (std::isfinite(pool_.start_m.x())) entries.push_back({Swatch::kSquare, Bgr(0.1, 0.3, 0.85), "start"});
  if (trail_drawn_) entries.push_back({Swatch::kThickLine, Bgr(0.75, 0.1, 0.45), "track"});
  if (!pool_.marks_m.empty()) entries.push_back({Swatch::kCross, Bgr(0.95, 0.45, 0.0), pool_.marks_label});
  const GridView& g = pool_.grid;
  if (options_.grid && g.present) {
    entries.push_back({Swatch::kLine, Bgr(0.25, 0.4, 0.6, 0.45), "maze cell"});
    if (g.border_cols > 0) entries.push_back({Swatch::kShade, Bgr(0.3, 0.4, 0.55, 0.18), "border: episode ends"});
    if (g.has_block) entries.push_back({Swatch::kThickLine, Bgr(0.15, 0.3, 0.55, 0.7), "fine-stage block"});
  }
  const bool standing = std::any_of(pool_.obstacles.begin(), pool_.obstacles.end(), [](const ObstacleView& o) { return !o.moves; });
  const bool moving = std::any_of(pool_.obstacles.begin(), pool_.obstacles.end(), [](const ObstacleView& o) { return o.moves; });
  if (standing) entries.push_back({Swatch::kBlock, Bgr(0.25, 0.2, 0.2), "obstacle"});
  if (moving) entries.push_back({Swatch::kBlock, Bgr(0.55, 0.3, 0.1), "moving obstacle"});
  if (moving) entries.push_back({Swatch::kLine, Bgr(0.55, 0.45, 0.4), "its route"});
  if (obstacle_trail_drawn_) entries.push_back({Swatch::kThickLine, Bgr(0.85, 0.5, 0.05), "obstacle's track"});
  if (!pool_.blowers.empty()) entries.push_back({Swatch::kArrow, Bgr(0.1, 0.15, 0.5), "blower"});
  const int sw = static_cast<int>(22 * k), gap = pad / 2;
  const auto width_of = [&](const KeyEntry& e) { return sw + gap + st.Width(e.words, kKeyText); };
  bool fits = true;
  int next_x = beside && scales_w > 0 ? x + scales_w + 2 * pad : x;
  for (size_t i = 0; fits && i < entries.size();) {
    // the next column: up to `rows` entries (all of them in a column HUD), as wide as its widest
    const size_t n = beside ? std::min(entries.size() - i, static_cast<size_t>(rows)) : entries.size() - i;
    int col_w = 0;
    for (size_t j = i; j < i + n; ++j) col_w = std::max(col_w, width_of(entries[j]));
    if (beside) {
      x = next_x;
      y = top;
      place(col_w, static_cast<int>(n) * line_h);
      y = top;
    }
    for (size_t j = i; j < i + n; ++j) {
      const KeyEntry& e = entries[j];
      const int w = width_of(e);
      if (x + w > r.x + r.width || y + line_h > r.y + r.height) {  // no room left: the rest are not keyed
        fits = false;
        break;
      }
      if (img) DrawSwatch(*img, e, cv::Rect(x, y + line_h / 4, sw, line_h / 2), th);
      st.Text(img, e.words, x + sw + gap, y + line_h - line_h / 3, kKeyText);
      hud_boxes_.push_back(cv::Rect(x, y, w, line_h));
      y += line_h;
    }
    i += n;
    next_x = x + col_w + 2 * pad;
  }
  *key_x = x;
  *key_y = y;
  return fits;
}

}  // namespace tacksim::render
