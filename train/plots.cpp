#include "train/plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "train/csv_log.h"

namespace voxgrasp {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(225, 225, 225), kDark(60, 60, 60), kMid(120, 120, 120);

cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }

// ---- ticks ----

struct Ticks {
  double lo = 0, hi = 1;
  std::vector<double> values;
  std::vector<std::string> labels;
};

double nice_step(double raw, bool integer) {
  const double e = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / e;
  double n = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 2.5 ? 2.5 : f <= 5.0 ? 5.0 : 10.0;
  if (integer && n == 2.5 && e < 10.0) n = 2.0;  // 2.5 is not an integer step below 25
  const double step = n * e;
  return integer ? std::max(1.0, step) : step;
}

std::string format_tick(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0.0;
  const double mag = std::max(std::abs(v), step);
  char buf[32];
  if (mag >= 1e5 || mag < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else {
    int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    if (std::abs(mant - 2.5) < 1e-6) ++decimals;
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

// Ticks at nice values inside [lo, hi]; the frame shows exactly [lo, hi].
Ticks linear_ticks(double lo, double hi, bool integer, int target = 8) {
  if (!(hi > lo)) {
    const double pad = integer ? 1.0 : (lo != 0.0 ? std::abs(lo) * 0.1 : 1.0);
    lo -= pad;
    hi += pad;
  }
  const double step = nice_step((hi - lo) / (target - 1), integer);
  Ticks t;
  t.lo = lo;
  t.hi = hi;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    t.values.push_back(v);
    t.labels.push_back(format_tick(v, step));
  }
  return t;
}

Ticks log_ticks(double lo, double hi) {
  int a = static_cast<int>(std::floor(std::log10(lo) + 1e-12));
  int b = static_cast<int>(std::ceil(std::log10(hi) - 1e-12));
  if (b <= a) b = a + 1;
  Ticks t;
  t.lo = std::pow(10.0, a);
  t.hi = std::pow(10.0, b);
  const bool minor = b - a <= 2;
  for (int k = a; k <= b; ++k) {
    for (double m : {1.0, 2.0, 5.0}) {
      if ((m != 1.0 && !minor) || (k == b && m != 1.0)) continue;
      const double v = m * std::pow(10.0, k);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      t.values.push_back(v);
      t.labels.push_back(buf);
    }
  }
  return t;
}

// ---- drawing helpers ----

// Text with its anchor at (x, y): halign 0 left / 1 centre / 2 right; y is the vertical centre.
void text(cv::Mat& img, const std::string& s, double x, double y, double scale, cv::Scalar color, int halign = 0,
          int thickness = 1) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, thickness, &base);
  const double ox = halign == 0 ? x : halign == 1 ? x - sz.width / 2.0 : x - sz.width;
  cv::putText(img, s, cv::Point(static_cast<int>(std::lround(ox)), static_cast<int>(std::lround(y + sz.height / 2.0))),
              kFont, scale, color, thickness, cv::LINE_AA);
}

int text_width(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base).width;
}

// Text rotated 90° counter-clockwise, centred at (cx, cy).
void vertical_text(cv::Mat& img, const std::string& s, int cx, int cy, double scale, cv::Scalar color) {
  if (s.empty()) return;
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  cv::Mat tmp(sz.height + base + 6, sz.width + 6, CV_8UC3, kWhite);
  cv::putText(tmp, s, cv::Point(3, sz.height + 3), kFont, scale, color, 1, cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect dst(cx - rot.cols / 2, cy - rot.rows / 2, rot.cols, rot.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.empty()) return;
  rot(cv::Rect(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height)).copyTo(img(clipped));
}

cv::Point pt(double x, double y) {
  return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, cv::Scalar color, int thickness, double dash = 8.0) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(len / dash));
  for (int i = 0; i < n; i += 2) {
    const double t0 = static_cast<double>(i) / n, t1 = std::min(1.0, static_cast<double>(i + 1) / n);
    cv::line(img, pt(a.x + t0 * (b.x - a.x), a.y + t0 * (b.y - a.y)),
             pt(a.x + t1 * (b.x - a.x), a.y + t1 * (b.y - a.y)), color, thickness, cv::LINE_AA);
  }
}

// Axes box, grid, ticks and tick labels, axis labels and title.
void draw_axes(cv::Mat& img, const PlotFrame& f, const Ticks& xt, const Ticks& yt, const std::string& title,
               const std::string& x_label, const std::string& y_label) {
  for (double v : xt.values) cv::line(img, pt(f.px(v), f.top), pt(f.px(v), f.bottom), kGrid, 1);
  for (double v : yt.values) cv::line(img, pt(f.left, f.py(v)), pt(f.right, f.py(v)), kGrid, 1);
  cv::rectangle(img, cv::Point(f.left, f.top), cv::Point(f.right, f.bottom), kDark, 1);
  int widest = 0;
  for (size_t i = 0; i < xt.values.size(); ++i) {
    const double x = f.px(xt.values[i]);
    cv::line(img, pt(x, f.bottom), pt(x, f.bottom + 5), kDark, 1);
    text(img, xt.labels[i], x, f.bottom + 16, 0.45, kDark, 1);
  }
  for (size_t i = 0; i < yt.values.size(); ++i) {
    const double y = f.py(yt.values[i]);
    cv::line(img, pt(f.left - 5, y), pt(f.left, y), kDark, 1);
    text(img, yt.labels[i], f.left - 8, y, 0.45, kDark, 2);
    widest = std::max(widest, text_width(yt.labels[i], 0.45));
  }
  text(img, x_label, (f.left + f.right) / 2.0, f.bottom + 42, 0.55, kBlack, 1);
  vertical_text(img, y_label, std::max(12, f.left - widest - 22), (f.top + f.bottom) / 2, 0.55, kBlack);
  // The title at 0.7, smaller when that would not fit between 10-pixel margins.
  const int room = img.cols - 20, wide = text_width(title, 0.7, 2);
  const double scale = wide > room ? 0.7 * room / wide : 0.7;
  text(img, title, img.cols / 2.0, f.top / 2.0, scale, kBlack, 1, 2);
}

struct LegendEntry {
  std::string name;
  cv::Scalar color;
  int kind = 0;  // 0 line, 1 filled square, 2 dashed line
};

cv::Size legend_size(const std::vector<LegendEntry>& entries) {
  int w = 0;
  for (const auto& e : entries) w = std::max(w, text_width(e.name, 0.5));
  return cv::Size(w + 50, static_cast<int>(entries.size()) * 22 + 10);
}

void draw_legend(cv::Mat& img, const std::vector<LegendEntry>& entries, cv::Rect box) {
  cv::rectangle(img, box, kWhite, cv::FILLED);
  cv::rectangle(img, box, kMid, 1);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int y = box.y + 16 + static_cast<int>(i) * 22;
    const LegendEntry& e = entries[i];
    if (e.kind == 0) {
      cv::line(img, cv::Point(box.x + 8, y), cv::Point(box.x + 36, y), e.color, 2, cv::LINE_AA);
    } else if (e.kind == 1) {
      cv::rectangle(img, cv::Point(box.x + 14, y - 7), cv::Point(box.x + 30, y + 7), e.color, cv::FILLED);
    } else {
      dashed_line(img, cv::Point2d(box.x + 8, y), cv::Point2d(box.x + 36, y), e.color, 2, 5.0);
    }
    text(img, e.name, box.x + 42, y, 0.5, kBlack, 0);
  }
}

void write_png(const std::string& path, const cv::Mat& img) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    VG_FAIL("write png: cannot write " << path << ": " << e.what());
  }
  VG_CHECK(ok, "write png: cannot write " << path);
}

}  // namespace

// ---- frame and colours ----

double PlotFrame::px(double x) const { return left + (x - x_min) / (x_max - x_min) * (right - left); }

double PlotFrame::py(double y) const {
  const double t = log_y ? (std::log10(y) - std::log10(y_min)) / (std::log10(y_max) - std::log10(y_min))
                         : (y - y_min) / (y_max - y_min);
  return bottom - t * (bottom - top);
}

Rgb series_color(int index) {
  static const std::array<Rgb, 10> palette = {{{31, 119, 180},
                                               {255, 127, 14},
                                               {44, 160, 44},
                                               {214, 39, 40},
                                               {148, 103, 189},
                                               {140, 86, 75},
                                               {227, 119, 194},
                                               {127, 127, 127},
                                               {188, 189, 34},
                                               {23, 190, 207}}};
  const int n = static_cast<int>(palette.size());
  return palette[static_cast<size_t>(((index % n) + n) % n)];
}

Rgb reliability_bar_color() { return {100, 149, 237}; }
Rgb reliability_gap_color() { return {240, 128, 128}; }

bool CurvePlotOptions::IsValid(std::string* why) const {
  std::string msg;
  if (width < 200 || height < 150)
    msg = "plot size " + std::to_string(width) + "x" + std::to_string(height) +
          " is too small, expected at least 200x150";
  else if (width > 8000 || height > 8000)
    msg = "plot size " + std::to_string(width) + "x" + std::to_string(height) + " exceeds 8000";
  else if (max_markers < 0) msg = "max_markers is " + std::to_string(max_markers) + ", expected >= 0";
  if (why) *why = msg;
  return msg.empty();
}

namespace {

struct CurveLayout {
  PlotFrame frame;
  Ticks xt, yt;
};

CurveLayout layout_curves(const std::vector<double>& x, const std::vector<PlotSeries>& series,
                          const CurvePlotOptions& o) {
  std::string why;
  VG_CHECK(o.IsValid(&why), "write_curves_png: " << why);
  VG_CHECK(!x.empty(), "write_curves_png: no x values");
  VG_CHECK(!series.empty(), "write_curves_png: no series");
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  bool integer_x = true;
  for (double v : x) {
    VG_CHECK(std::isfinite(v), "write_curves_png: x value " << v << " is not finite");
    xlo = std::min(xlo, v);
    xhi = std::max(xhi, v);
    integer_x = integer_x && v == std::round(v);
  }
  for (const PlotSeries& s : series) {
    VG_CHECK(s.y.size() == x.size(), "write_curves_png: series '" << s.name << "' has " << s.y.size() << " values for "
                                                                  << x.size() << " x values");
    for (double v : s.y) {
      if (!std::isfinite(v) || (o.log_y && v <= 0.0)) continue;
      ylo = std::min(ylo, v);
      yhi = std::max(yhi, v);
    }
  }
  VG_CHECK(ylo <= yhi, "write_curves_png: no finite" << (o.log_y ? " positive" : "") << " value to plot");
  CurveLayout L;
  L.xt = linear_ticks(xlo, xhi, integer_x);
  if (o.log_y) {
    L.yt = log_ticks(ylo, yhi);
  } else {
    // 5% head room so curves do not run along the frame.
    const double pad = (yhi - ylo) * 0.05;
    L.yt = linear_ticks(ylo - pad, yhi + pad, false);
  }
  PlotFrame& f = L.frame;
  int widest = 0;
  for (const auto& s : L.yt.labels) widest = std::max(widest, text_width(s, 0.45));
  f.left = std::min(o.width / 3, 40 + widest + (o.y_label.empty() ? 0 : 22));
  f.right = o.width - 25;
  f.top = 50;
  f.bottom = o.height - 62;
  f.x_min = L.xt.lo;
  f.x_max = L.xt.hi;
  f.y_min = L.yt.lo;
  f.y_max = L.yt.hi;
  f.log_y = o.log_y;
  return L;
}

}  // namespace

PlotFrame curves_frame(const std::vector<double>& x, const std::vector<PlotSeries>& series,
                       const CurvePlotOptions& options) {
  return layout_curves(x, series, options).frame;
}

void write_curves_png(const std::string& path, const std::string& title, const std::vector<double>& x,
                      const std::vector<PlotSeries>& series, const CurvePlotOptions& o) {
  const CurveLayout L = layout_curves(x, series, o);
  const PlotFrame& f = L.frame;
  cv::Mat img(o.height, o.width, CV_8UC3, kWhite);
  draw_axes(img, f, L.xt, L.yt, title, o.x_label, o.y_label);

  // Series: polylines broken at missing values, markers when points are few.
  std::vector<cv::Point> all_points;
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar color = bgr(series_color(static_cast<int>(s)));
    const std::vector<double>& y = series[s].y;
    auto ok = [&](size_t i) { return std::isfinite(y[i]) && (!o.log_y || y[i] > 0.0); };
    int valid = 0;
    for (size_t i = 0; i < y.size(); ++i) valid += ok(i);
    for (size_t i = 0; i + 1 < y.size(); ++i) {
      if (!ok(i)) continue;
      size_t j = i + 1;
      if (o.connect_gaps)
        while (j < y.size() && !ok(j)) ++j;
      if (j >= y.size() || !ok(j)) continue;
      const cv::Point2d a(f.px(x[i]), f.py(y[i])), b(f.px(x[j]), f.py(y[j]));
      cv::line(img, pt(a.x, a.y), pt(b.x, b.y), color, 2, cv::LINE_AA);
      // Samples along the segment, so the legend avoids lines as well as markers.
      const int n = std::min(2000, static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 4.0));
      for (int k = 1; k < n; ++k) {
        const double t = static_cast<double>(k) / n;
        all_points.push_back(pt(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)));
      }
    }
    for (size_t i = 0; i < y.size(); ++i) {
      if (!ok(i)) continue;
      const cv::Point p = pt(f.px(x[i]), f.py(y[i]));
      all_points.push_back(p);
      if (valid <= o.max_markers || valid == 1) cv::circle(img, p, 3, color, cv::FILLED, cv::LINE_AA);
    }
  }

  // Legend in the corner of the plot area that covers the fewest data points.
  std::vector<LegendEntry> entries;
  for (size_t s = 0; s < series.size(); ++s)
    entries.push_back({series[s].name, bgr(series_color(static_cast<int>(s))), 0});
  const cv::Size ls = legend_size(entries);
  const int m = 10;
  const std::array<cv::Rect, 4> corners = {
      cv::Rect(f.right - m - ls.width, f.top + m, ls.width, ls.height),
      cv::Rect(f.left + m, f.top + m, ls.width, ls.height),
      cv::Rect(f.right - m - ls.width, f.bottom - m - ls.height, ls.width, ls.height),
      cv::Rect(f.left + m, f.bottom - m - ls.height, ls.width, ls.height)};
  size_t best = 0, best_count = std::numeric_limits<size_t>::max();
  for (size_t c = 0; c < corners.size(); ++c) {
    size_t count = 0;
    const cv::Rect grown(corners[c].x - 6, corners[c].y - 6, corners[c].width + 12, corners[c].height + 12);
    for (const cv::Point& p : all_points) count += grown.contains(p);
    if (count < best_count) {
      best = c;
      best_count = count;
    }
  }
  draw_legend(img, entries, corners[best]);
  write_png(path, img);
}

void write_csv_curves_png(const std::string& csv_path, const std::string& png_path, const std::string& title,
                          const std::string& x_column, const std::vector<std::string>& y_columns,
                          const CurvePlotOptions& options) {
  VG_CHECK(!y_columns.empty(), "write_csv_curves_png: no y columns for " << csv_path);
  const CsvTable table = read_csv(csv_path);
  const std::vector<double> xs = table.numbers(x_column);
  std::vector<std::vector<double>> ys;
  for (const std::string& c : y_columns) ys.push_back(table.numbers(c));
  std::vector<double> x;
  std::vector<PlotSeries> series(y_columns.size());
  for (size_t s = 0; s < y_columns.size(); ++s) series[s].name = y_columns[s];
  for (size_t r = 0; r < xs.size(); ++r) {
    if (!std::isfinite(xs[r])) continue;
    x.push_back(xs[r]);
    for (size_t s = 0; s < ys.size(); ++s) series[s].y.push_back(ys[s][r]);
  }
  VG_CHECK(!x.empty(), "write_csv_curves_png: " << csv_path << " has no rows with a numeric '" << x_column << "'");
  CurvePlotOptions o = options;
  if (o.x_label == CurvePlotOptions{}.x_label) o.x_label = x_column;
  o.connect_gaps = true;
  write_curves_png(png_path, title, x, series, o);
}

// ---- reliability diagram ----

PlotFrame reliability_frame(const ReliabilityPlotOptions& o) {
  VG_CHECK(o.width >= 200 && o.height >= 200 && o.width <= 8000 && o.height <= 8000,
           "write_reliability_png: plot size " << o.width << "x" << o.height << ", expected 200..8000 each");
  PlotFrame f;
  f.left = 80;
  f.right = o.width - 25;
  f.top = 50;
  f.bottom = o.height - 62;
  f.x_min = 0.0;
  f.x_max = 1.0;
  f.y_min = 0.0;
  f.y_max = 1.0;
  return f;
}

void write_reliability_png(const std::string& path, const Calibration& cal, const std::string& title,
                           const ReliabilityPlotOptions& o) {
  VG_CHECK(!cal.bins.empty(), "write_reliability_png: calibration has no bins");
  const PlotFrame f = reliability_frame(o);
  cv::Mat img(o.height, o.width, CV_8UC3, kWhite);
  Ticks t;
  for (int i = 0; i <= 10; ++i) {
    t.values.push_back(i / 10.0);
    t.labels.push_back(format_tick(i / 10.0, 0.1));
  }
  char head[160];
  std::snprintf(head, sizeof head, "%s  (ECE %.4f, MCE %.4f, n %lld)", title.c_str(), cal.ece, cal.mce,
                static_cast<long long>(cal.count));
  const bool top_label = cal.mode == CalibrationMode::kConfidence;
  draw_axes(img, f, t, t, head, top_label ? "confidence" : "mean predicted probability",
            top_label ? "accuracy" : "fraction of positives");

  const cv::Scalar bar = bgr(reliability_bar_color()), gap = bgr(reliability_gap_color());
  const cv::Scalar bar_edge(bar[0] * 0.6, bar[1] * 0.6, bar[2] * 0.6);
  for (const ReliabilityBin& b : cal.bins) {
    if (b.count == 0) continue;
    const int x0 = static_cast<int>(std::lround(f.px(b.lower))) + 1;
    const int x1 = static_cast<int>(std::lround(f.px(b.upper))) - 1;
    const int y_acc = static_cast<int>(std::lround(f.py(b.accuracy)));
    cv::rectangle(img, cv::Point(x0, y_acc), cv::Point(x1, f.bottom - 1), bar, cv::FILLED);
    cv::rectangle(img, cv::Point(x0, y_acc), cv::Point(x1, f.bottom - 1), bar_edge, 1);
    // Gap between accuracy and mean confidence, blended over whatever is there.
    const int y_conf = static_cast<int>(std::lround(f.py(b.mean_confidence)));
    const cv::Rect g(cv::Point(x0, std::min(y_acc, y_conf)), cv::Point(x1 + 1, std::max(y_acc, y_conf) + 1));
    if (g.height > 1) {
      cv::Mat roi = img(g);
      cv::Mat tint(roi.size(), roi.type(), gap);
      cv::addWeighted(roi, 0.45, tint, 0.55, 0.0, roi);
    }
    // Count above the bar (inside its top when there is no room).
    char buf[32];
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(b.count));
    const double top = std::min(y_acc, y_conf);
    const double cx = (x0 + x1) / 2.0;
    if (top - 12 > f.top) text(img, buf, cx, top - 10, 0.4, kDark, 1);
    else text(img, buf, cx, top + 12, 0.4, kBlack, 1);
  }
  dashed_line(img, cv::Point2d(f.px(0.0), f.py(0.0)), cv::Point2d(f.px(1.0), f.py(1.0)), kDark, 1);

  const std::vector<LegendEntry> entries = {
      {top_label ? "accuracy (count above)" : "fraction positive (count above)", bar, 1},
      {"gap to mean confidence", gap, 1},
      {"perfect calibration", kDark, 2}};
  const cv::Size ls = legend_size(entries);
  draw_legend(img, entries, cv::Rect(f.left + 10, f.top + 10, ls.width, ls.height));
  write_png(path, img);
}

}  // namespace voxgrasp
