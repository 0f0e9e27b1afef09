#pragma once
// Line plots written as PNG (PLplot, cairo driver): one figure of stacked panels sharing the
// x axis, like the paper's Figs. 2-5 (d and sigma against time).

#include <string>
#include <vector>

namespace hoverguard {

struct PlotSeries {
  std::string label;       // legend entry; empty for none
  std::vector<double> x;   // same length as y
  std::vector<double> y;
};

struct PlotPanel {
  std::string y_label;
  std::vector<PlotSeries> series;
  // Horizontal reference lines (e.g. analytic equilibria), drawn dashed.
  std::vector<double> reference_levels;
};

struct Figure {
  std::string title;
  std::string x_label;
  std::vector<PlotPanel> panels;  // stacked top to bottom
  int width_px = 1000;
  int height_px = 700;
};

// Writes `figure` to `path` as PNG. Throws std::runtime_error naming the path when the file
// cannot be written, and std::invalid_argument when a series has x and y of different lengths
// or the figure has no panel.
void WriteFigurePng(const Figure& figure, const std::string& path);

}  // namespace hoverguard
