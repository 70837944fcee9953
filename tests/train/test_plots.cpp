// Plots: files are written at the requested size, and plotted data change the pixels where the
// frame says they are (and only there).
#include "train/plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "train/csv_log.h"

namespace voxgrasp {
namespace {

namespace fs = std::filesystem;

std::string out_path(const std::string& name) {
  // VOXGRASP_PLOT_DIR keeps the pictures for a look; otherwise a temporary folder.
  const char* keep = std::getenv("VOXGRASP_PLOT_DIR");
  const fs::path dir =
      keep ? fs::path(keep) : fs::temp_directory_path() / ("voxgrasp_test_plots_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p.string();
}

// Smallest colour distance to `c` among the pixels within `r` of (col, row).
double nearest(const cv::Mat& img, double col, double row, Rgb c, int r = 2) {
  double best = 1e9;
  const int x0 = static_cast<int>(std::lround(col)), y0 = static_cast<int>(std::lround(row));
  for (int y = y0 - r; y <= y0 + r; ++y)
    for (int x = x0 - r; x <= x0 + r; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const double d = std::abs(p[2] - c.r) + std::abs(p[1] - c.g) + std::abs(p[0] - c.b);
      best = std::min(best, d);
    }
  return best;
}

TEST(Plots, CurvesFileHasTheRequestedSize) {
  const std::string path = out_path("curves_size.png");
  std::vector<double> epochs, train, val;
  for (int e = 1; e <= 30; ++e) {
    epochs.push_back(e);
    train.push_back(1.0 / e + 0.05);
    val.push_back(1.2 / std::sqrt(e) + 0.1);
  }
  CurvePlotOptions o;
  o.width = 800;
  o.height = 500;
  o.y_label = "loss";
  write_curves_png(path, "Grasp classifier loss", epochs, {{"train", train}, {"validation", val}}, o);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_GT(fs::file_size(path), 1000u);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 500);
}

TEST(Plots, AKnownLinePassesWhereTheFrameSaysAndNowhereElse) {
  const std::string path = out_path("curves_line.png");
  std::vector<double> x, diag, flat;
  for (int i = 0; i <= 10; ++i) {
    x.push_back(i);
    diag.push_back(i);    // y = x
    flat.push_back(2.0);  // y = 2
  }
  const std::vector<PlotSeries> series = {{"y = x", diag}, {"y = 2", flat}};
  write_curves_png(path, "lines", x, series);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const PlotFrame f = curves_frame(x, series);
  EXPECT_LE(f.x_min, 0.0);
  EXPECT_GE(f.x_max, 10.0);
  EXPECT_GT(f.right - f.left, 600);

  const Rgb c0 = series_color(0), c1 = series_color(1);
  // On the lines, including between the data points (the segments, not only the markers).
  for (double t : {0.5, 3.0, 4.25, 6.5, 9.5}) {
    EXPECT_LT(nearest(img, f.px(t), f.py(t), c0), 40.0) << "y = x at " << t;
    EXPECT_LT(nearest(img, f.px(t), f.py(2.0), c1), 40.0) << "y = 2 at " << t;
  }
  // Far from both lines (data (8, 5) and (2, 8)): neither colour is there.
  for (auto [dx, dy] : {std::pair<double, double>{8.0, 5.0}, {2.0, 8.0}}) {
    EXPECT_GT(nearest(img, f.px(dx), f.py(dy), c0, 3), 100.0);
    EXPECT_GT(nearest(img, f.px(dx), f.py(dy), c1, 3), 100.0);
  }
  // The series changes pixels: the same plot without it has no series-0 colour on the line.
  const std::string path2 = out_path("curves_line_without.png");
  write_curves_png(path2, "lines", x, {{"placeholder", flat}});
  const cv::Mat img2 = cv::imread(path2, cv::IMREAD_COLOR);
  const PlotFrame f2 = curves_frame(x, {{"placeholder", flat}});
  // Series 0 of the second plot is y = 2 in colour c0; away from y = 2 there is no c0.
  EXPECT_GT(nearest(img2, f2.px(6.5), f2.py(6.5), c0), 100.0);
}

TEST(Plots, LogAxisAndGaps) {
  const std::string path = out_path("curves_log.png");
  std::vector<double> x = {1, 2, 3, 4, 5, 6};
  std::vector<double> y = {1.0, 0.1, std::nan(""), 0.01, 0.003, 0.001};
  CurvePlotOptions o;
  o.log_y = true;
  o.y_label = "loss (log)";
  write_curves_png(path, "log loss", x, {{"loss", y}}, o);
  const PlotFrame f = curves_frame(x, {{"loss", y}}, o);
  EXPECT_LE(f.y_min, 0.001);
  EXPECT_GE(f.y_max, 1.0);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  // On the segment from (4, 0.01) to (5, 0.003) in log space.
  const double ym = std::sqrt(0.01 * 0.003);
  EXPECT_LT(nearest(img, f.px(4.5), f.py(ym), series_color(0)), 40.0);
  // No segment across the gap between x = 2 and x = 4.
  EXPECT_GT(nearest(img, f.px(3.0), f.py(std::sqrt(0.1 * 0.01)), series_color(0), 3), 100.0);
}

TEST(Plots, CurvesRejectBadInput) {
  const std::string path = out_path("bad.png");
  EXPECT_THROW(write_curves_png(path, "t", {}, {{"a", {}}}), Error);
  EXPECT_THROW(write_curves_png(path, "t", {1, 2}, {{"a", {1}}}), Error);
  EXPECT_THROW(write_curves_png(path, "t", {1, 2}, {{"a", {std::nan(""), std::nan("")}}}), Error);
  EXPECT_THROW(write_curves_png(path, "t", {1, 2}, {}), Error);
  CurvePlotOptions tiny;
  tiny.width = 10;
  EXPECT_THROW(write_curves_png(path, "t", {1, 2}, {{"a", {1, 2}}}, tiny), Error);
  EXPECT_THROW(write_curves_png("/proc/voxgrasp/no/such/dir/x.png", "t", {1, 2}, {{"a", {1, 2}}}), Error);
  // A single point and a constant series still plot.
  EXPECT_NO_THROW(write_curves_png(path, "t", {3}, {{"a", {0.5}}}));
}

TEST(Plots, CurvesFromACsvLog) {
  const std::string csv = out_path("log.csv");
  {
    CsvLog log(csv, {"epoch", "train_loss", "val_loss"});
    for (int e = 1; e <= 12; ++e) {
      auto row = log.row();
      row.set("epoch", e).set("train_loss", 2.0 / e);
      if (e % 3 == 0) row.set("val_loss", 2.5 / e);  // validated every third epoch
      row.write();
    }
  }
  const std::string png = out_path("from_csv.png");
  write_csv_curves_png(csv, png, "from csv", "epoch", {"train_loss", "val_loss"});
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  std::vector<double> x;
  std::vector<double> train, val;
  for (int e = 1; e <= 12; ++e) {
    x.push_back(e);
    train.push_back(2.0 / e);
    val.push_back(e % 3 == 0 ? 2.5 / e : std::nan(""));
  }
  const PlotFrame f = curves_frame(x, {{"train_loss", train}, {"val_loss", val}});
  EXPECT_LT(nearest(img, f.px(4.5), f.py((2.0 / 4 + 2.0 / 5) / 2), series_color(0)), 40.0);
  EXPECT_LT(nearest(img, f.px(6.0), f.py(2.5 / 6), series_color(1)), 40.0);  // a marker
  // The validation points are joined across the epochs without a value.
  EXPECT_LT(nearest(img, f.px(7.5), f.py((2.5 / 6 + 2.5 / 9) / 2), series_color(1)), 40.0);
  EXPECT_THROW(write_csv_curves_png(csv, png, "t", "epoch", {"nope"}), Error);
  EXPECT_THROW(write_csv_curves_png(csv, png, "t", "nope", {"val_loss"}), Error);
}

TEST(Plots, ReliabilityDiagramBarsReachEachBinsAccuracy) {
  // Positive-class bins: around 0.15 the fraction positive is 0.2 (n 5), around 0.55 it is 0.6
  // (n 10), around 0.85 it is 0.8 (n 20).
  std::vector<double> p;
  std::vector<int> y;
  auto add = [&](double prob, int n, int positives) {
    for (int i = 0; i < n; ++i) {
      p.push_back(prob);
      y.push_back(i < positives ? 1 : 0);
    }
  };
  add(0.15, 5, 1);
  add(0.55, 10, 6);
  add(0.85, 20, 16);
  const Calibration cal = calibration(p, y, 10, CalibrationMode::kPositiveClass);
  const std::string path = out_path("reliability.png");
  ReliabilityPlotOptions o;
  o.width = 700;
  o.height = 700;
  write_reliability_png(path, cal, "Validation", o);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 700);
  EXPECT_EQ(img.rows, 700);
  const PlotFrame f = reliability_frame(o);
  const Rgb bar = reliability_bar_color();
  for (const auto& [centre, acc] : {std::pair<double, double>{0.15, 0.2}, {0.55, 0.6}, {0.85, 0.8}}) {
    // Inside the bar (half its height) and just below the lower of accuracy and mean confidence
    // (where the gap shading starts): bar colour.
    const double conf = centre;  // every sample of the bin has p = centre
    EXPECT_LT(nearest(img, f.px(centre - 0.02), f.py(acc / 2), bar, 1), 10.0) << centre;
    EXPECT_LT(nearest(img, f.px(centre - 0.02), f.py(std::min(acc, conf) - 0.015), bar, 1), 10.0) << centre;
    // Between accuracy and confidence: shaded, so no longer the plain bar colour.
    EXPECT_GT(nearest(img, f.px(centre - 0.02), f.py((acc + conf) / 2), bar, 0), 30.0) << centre;
    // Well above the bar's top: not bar colour.
    EXPECT_GT(nearest(img, f.px(centre - 0.02), f.py(std::max(acc, conf) + 0.1), bar, 1), 60.0) << centre;
  }
  // An empty bin has no bar.
  EXPECT_GT(nearest(img, f.px(0.35), f.py(0.05), bar, 2), 60.0);

  Calibration empty;
  EXPECT_THROW(write_reliability_png(path, empty), Error);
}

// Whether any pixel of columns [c0, c1) in rows [r0, r1) is darker than near-white.
bool any_ink(const cv::Mat& img, int r0, int r1, int c0, int c1) {
  for (int y = r0; y < r1; ++y)
    for (int x = c0; x < c1; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] < 200 || p[1] < 200 || p[2] < 200) return true;
    }
  return false;
}

TEST(Plots, LongTitlesStayInsideThePicture) {
  std::vector<double> p{0.1, 0.4, 0.6, 0.9};
  std::vector<int> y{0, 0, 1, 1};
  const Calibration cal = calibration(p, y, 10, CalibrationMode::kPositiveClass);
  // The title evaluate writes for a classifier on held-out objects, and a longer one.
  for (const std::string title : {std::string("Grasp classifier (held-out objects)"),
                                  std::string("Grasp classifier (held-out objects of runs/quickstart/grasps/grasps.h5, "
                                              "every grasp type)")}) {
    const std::string path = out_path("reliability_title.png");
    write_reliability_png(path, cal, title);
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    const PlotFrame f = reliability_frame();
    EXPECT_TRUE(any_ink(img, 0, f.top, 0, img.cols)) << "no title drawn: " << title;
    EXPECT_FALSE(any_ink(img, 0, f.top, 0, 8)) << "title cut at the left: " << title;
    EXPECT_FALSE(any_ink(img, 0, f.top, img.cols - 8, img.cols)) << "title cut at the right: " << title;
  }
}

TEST(Plots, ReliabilityDiagramTopLabelMode) {
  std::vector<double> p;
  std::vector<int> y;
  for (int i = 0; i < 200; ++i) {
    const double q = (i % 100) / 100.0;
    p.push_back(q);
    y.push_back((i * 37) % 100 < q * 100 ? 1 : 0);
  }
  const Calibration cal = calibration(p, y, 10);
  const std::string path = out_path("reliability_top_label.png");
  write_reliability_png(path, cal, "Top-label");
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 800);
}

}  // namespace
}  // namespace voxgrasp
