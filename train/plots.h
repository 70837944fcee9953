// PNG pictures for training and evaluation: line plots of curves per epoch (training and validation
// loss, accuracy, ...) and reliability diagrams. OpenCV draws them; it stays inside plots.cpp.
//
//   write_curves_png(run_dir + "/loss.png", "Grasp classifier loss", epochs,
//                    {{"train", train_loss}, {"validation", val_loss}});
//   write_reliability_png(run_dir + "/reliability.png", calibration(p, labels), "Validation");
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "train/metrics.h"

namespace voxgrasp {

struct PlotSeries {
  std::string name;       // legend entry
  std::vector<double> y;  // one value per x; NaN (or <= 0 on a log axis) leaves a gap
};

struct CurvePlotOptions {
  int width = 960;  // pixels
  int height = 600;
  std::string x_label = "epoch";
  std::string y_label;
  bool log_y = false;
  int max_markers = 40;       // draws point markers when a series has at most this many points
  bool connect_gaps = false;  // join the points on either side of missing values (e.g. a
                              // validation curve logged every few epochs)

  bool IsValid(std::string* why) const;
};

// The plot area in pixels and the data range it shows; maps data coordinates to pixel centres
// (column, row). Exposed so that tests and overlays can find where a value is drawn.
struct PlotFrame {
  int left = 0, top = 0, right = 0, bottom = 0;  // plot area, inclusive pixel bounds
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  bool log_y = false;
  double px(double x) const;  // column
  double py(double y) const;  // row (grows downwards)
};

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
// Colour of the i-th series (a 10-colour qualitative palette, repeating).
Rgb series_color(int index);

// The frame write_curves_png uses for these data (ranges rounded out to tick values).
PlotFrame curves_frame(const std::vector<double>& x, const std::vector<PlotSeries>& series,
                       const CurvePlotOptions& options = {});

// Line plot with axes, ticks, tick labels, axis labels, a grid, a title and a legend. Throws
// voxgrasp::Error on an empty x, a series whose length differs from x, no finite value to plot,
// invalid options or a file that cannot be written.
void write_curves_png(const std::string& path, const std::string& title, const std::vector<double>& x,
                      const std::vector<PlotSeries>& series, const CurvePlotOptions& options = {});

// Curves from a CSV log (train/csv_log.h): the y columns against the x column (e.g. "epoch"); rows
// whose x is empty or not a number are skipped; empty y fields are joined over (connect_gaps is
// forced on, so a validation curve logged every few epochs is one line). Throws for a missing
// column or a log without data rows.
void write_csv_curves_png(const std::string& csv_path, const std::string& png_path, const std::string& title,
                          const std::string& x_column, const std::vector<std::string>& y_columns,
                          const CurvePlotOptions& options = {});

// Reliability diagram: per bin, a bar up to the bin's accuracy with its count written above, the gap
// to the bin's mean confidence shaded, and the diagonal of perfect calibration; ECE in the title.
struct ReliabilityPlotOptions {
  int width = 800;
  int height = 800;
};
PlotFrame reliability_frame(const ReliabilityPlotOptions& options = {});
// Colours of the bars and of the gap shading.
Rgb reliability_bar_color();
Rgb reliability_gap_color();
void write_reliability_png(const std::string& path, const Calibration& calibration,
                           const std::string& title = "Reliability", const ReliabilityPlotOptions& options = {});

}  // namespace voxgrasp
