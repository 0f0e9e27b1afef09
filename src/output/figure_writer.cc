#include "src/output/figure_writer.h"

#include <plplot.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

// PLplot notes that shape this file (PLplot 5.15, Debian 12):
//  * All PLplot state is global. Each call makes its own stream (plmkstrm) and frees it
//    (plend1), restoring the caller's current stream, and a mutex serialises the calls.
//  * PLplot never opens the output by name here. Given a name (plsfnam), its plOpenFile treats
//    "-" as stdout, drops any "%n" from the name (family-file numbering), prompts on stdin when
//    the name is empty, and when fopen fails it retries 11 times and then calls
//    plexit("Too many tries."), which prints to stderr and exit(1)s the process. So the file is
//    opened here (that open is the writability check) and handed over with plsfile; plend1
//    closes it.
//  * An unknown device makes plinit prompt on stdin for another, so "pngcairo" is looked up
//    with plgFileDevs first.
//  * plabort (recoverable errors) prints to stderr unless the stream has plsError buffers; they
//    are set, and a recorded error becomes a std::runtime_error.
//  * Text goes through PLplot's escape sequences ('#' starts one), so user text is escaped.
//  * pngcairo writes the PNG at the end of the page: exactly one page is drawn.
//  * PLplot's automatic tick labels put a "(x10^n)" note above the axis, into the panel above;
//    ticks are chosen and labelled here instead (plslabelfunc).
//  * pllegend cannot measure without drawing: each legend is first drawn in the background
//    colour on the blank page to learn its size, then placed in a corner free of data.

namespace hoverguard {
namespace {

// Colour map 0. Index 0 is the background.
constexpr PLINT kBackground = 0;
constexpr PLINT kForeground = 1;  // axes, tick labels, text
constexpr PLINT kGrid = 2;
constexpr PLINT kReference = 3;
constexpr PLINT kLegendFrame = 4;
constexpr PLINT kFirstSeriesColour = 5;
// Series colours: the "tab10" palette, distinct and readable on white.
constexpr int kSeriesColours = 10;
constexpr std::array<std::array<PLINT, 3>, kFirstSeriesColour + kSeriesColours> kPalette = {{
    {255, 255, 255},  // background
    {0, 0, 0},        // foreground
    {225, 225, 225},  // grid
    {90, 90, 90},     // reference levels
    {150, 150, 150},  // legend frame
    {31, 119, 180},   // blue
    {214, 39, 40},    // red
    {44, 160, 44},    // green
    {255, 127, 14},   // orange
    {148, 103, 189},  // purple
    {140, 86, 75},    // brown
    {227, 119, 194},  // pink
    {127, 127, 127},  // grey
    {188, 189, 34},   // olive
    {23, 190, 207},   // cyan
}};

// cairo image surfaces are limited to 32767 pixels a side.
constexpr int kMaxPixels = 32767;
constexpr int kMinPixels = 64;

// Points beyond this magnitude are skipped like non-finite ones: PLplot's world-to-device
// transform would overflow on them.
constexpr double kMaxMagnitude = 1e300;

constexpr double kXMargin = 0.02;  // of the data span, each side
constexpr double kYMargin = 0.06;

constexpr double kSeriesWidth = 2.0;  // line widths, in pixels with the cairo driver
constexpr double kReferenceWidth = 1.5;
constexpr double kAxisWidth = 1.0;
constexpr double kGridWidth = 1.0;

bool Plottable(double v) { return std::isfinite(v) && std::abs(v) <= kMaxMagnitude; }

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool empty = true;
  void Add(double v) {
    if (!Plottable(v)) return;
    if (empty) {
      lo = hi = v;
      empty = false;
    } else {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
};

struct Window {
  double lo = 0.0;
  double hi = 1.0;
};

// The data range widened by `margin` of its span on each side. A constant range gets a window
// of +-10% of its value (or +-1 around zero); an empty one [0, 1].
Window Pad(const Range& range, double margin) {
  if (range.empty) return {0.0, 1.0};
  const double magnitude = std::max(std::abs(range.lo), std::abs(range.hi));
  const double half_span = 0.5 * range.hi - 0.5 * range.lo;  // halves first: no overflow
  // A span too small to label distinctly (under 1e-7 relative) counts as constant.
  const double pad = half_span > 1e-7 * magnitude && half_span > 0.0
                         ? 2.0 * half_span * margin
                         : (magnitude > 0.0 ? 0.1 * magnitude : 1.0);
  return {range.lo - pad, range.hi + pad};
}

// PLplot text uses '#' as its escape character; "##" is a literal '#'.
std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

// ---- Axis ticks and labels (see the notes at the top).

struct AxisFormat {
  double step = 1.0;        // tick spacing
  bool scientific = false;  // "1.5e-4" instead of "0.00015"
  int digits = 0;           // decimals (fixed) or mantissa decimals (scientific)
};

// Smallest 1-2-2.5-5 step giving at most `max_ticks` intervals over the window.
double NiceStep(const Window& w, int max_ticks) {
  const double raw = (0.5 * w.hi - 0.5 * w.lo) * 2.0 / max_ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0}) {
    if (m * magnitude >= raw * (1.0 - 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

// Ticks PLplot draws in the window: the multiples of the step.
std::vector<double> Ticks(const Window& w, double step) {
  std::vector<double> ticks;
  for (double k = std::ceil(w.lo / step); k * step <= w.hi && ticks.size() < 100; k += 1.0) {
    ticks.push_back(k * step);
  }
  return ticks;
}

std::string Printf(const char* format, int digits, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, digits, value);
  return buffer;
}

AxisFormat ChooseFormat(const Window& w, int max_ticks) {
  AxisFormat f;
  f.step = NiceStep(w, max_ticks);
  const double largest = std::max(std::abs(w.lo), std::abs(w.hi));
  const int largest_exponent = static_cast<int>(std::floor(std::log10(largest)));
  f.scientific = largest_exponent >= 6 || largest_exponent <= -4;
  // The fewest digits that print every tick to within a millionth of the step.
  const char* format = f.scientific ? "%.*e" : "%.*f";
  auto error = [&](double tick) {
    return std::abs(std::strtod(Printf(format, f.digits, tick).c_str(), nullptr) - tick);
  };
  for (double tick : Ticks(w, f.step)) {
    while (f.digits < 15 && error(tick) > 1e-6 * f.step) ++f.digits;
  }
  return f;
}

std::string FormatTick(double value, const AxisFormat& f) {
  if (std::abs(value) < 1e-6 * f.step) value = 0.0;  // "0", not "1.3e-17"
  if (f.scientific && value != 0.0) {
    // "1.5e-04" -> "1.5e-4", "2.0e+06" -> "2.0e6"
    std::string text = Printf("%.*e", f.digits, value);
    const std::size_t e = text.find('e');
    std::string exponent = text.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent = exponent.substr(1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return text.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
  }
  std::string text = Printf("%.*f", f.scientific ? 0 : f.digits, value);
  if (text[0] == '-' && std::strtod(text.c_str(), nullptr) == 0.0) text.erase(0, 1);
  return text;
}

// Longest tick label in the window, in characters.
std::size_t LongestLabel(const Window& w, const AxisFormat& f) {
  std::size_t longest = 1;
  for (double tick : Ticks(w, f.step)) longest = std::max(longest, FormatTick(tick, f).size());
  return longest;
}

struct TickLabels {
  AxisFormat x, y;
};

void LabelTick(PLINT axis, PLFLT value, char* label, PLINT length, PLPointer data) {
  const TickLabels& labels = *static_cast<const TickLabels*>(data);
  const std::string text = FormatTick(value, axis == PL_X_AXIS ? labels.x : labels.y);
  std::snprintf(label, static_cast<std::size_t>(length), "%s", text.c_str());
}

PLINT SeriesColour(std::size_t i) {
  return kFirstSeriesColour + static_cast<PLINT>(i % kSeriesColours);
}
// Solid for the first ten series, then PLplot's broken styles 2..8 once colours repeat.
PLINT SeriesStyle(std::size_t i) { return 1 + static_cast<PLINT>((i / kSeriesColours) % 8); }

// Calls `segment(x0, y0, x1, y1)` for each pair of consecutive plottable points and
// `point(x, y)` for each plottable point with no plottable neighbour.
template <typename Segment, typename Point>
void ForEachPiece(const PlotSeries& s, Segment segment, Point point) {
  const std::size_t n = s.x.size();
  auto ok = [&](std::size_t i) { return Plottable(s.x[i]) && Plottable(s.y[i]); };
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    const bool prev = i > 0 && ok(i - 1);
    const bool next = i + 1 < n && ok(i + 1);
    if (next) segment(s.x[i], s.y[i], s.x[i + 1], s.y[i + 1]);
    if (!prev && !next) point(s.x[i], s.y[i]);
  }
}

// Draws the plottable runs of a series as polylines (isolated points as dots).
void DrawSeries(const PlotSeries& s) {
  std::vector<PLFLT> xs, ys;
  auto flush = [&] {
    if (xs.size() >= 2) {
      plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    } else if (xs.size() == 1) {
      plssym(0.0, 1.5);
      plpoin(1, xs.data(), ys.data(), 17);  // Hershey 17: filled circle
    }
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (Plottable(s.x[i]) && Plottable(s.y[i])) {
      xs.push_back(s.x[i]);
      ys.push_back(s.y[i]);
    } else {
      flush();
    }
  }
  flush();
}

// Liang-Barsky: does the segment (x0,y0)-(x1,y1) meet the box [bx0,bx1] x [by0,by1]?
bool SegmentMeetsBox(double x0, double y0, double x1, double y1, double bx0, double bx1, double by0,
                     double by1) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - bx0, bx1 - x0, y0 - by0, by1 - y0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
    } else {
      const double t = q[k] / p[k];
      if (p[k] < 0.0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
      if (t0 > t1) return false;
    }
  }
  return true;
}

// What a panel's legend shows: its series with non-empty labels.
struct Legend {
  std::vector<std::string> text;  // escaped
  std::vector<PLINT> colours, styles;
  bool Empty() const { return text.empty(); }
};

// Legend size in the panel's viewport coordinates.
struct LegendBox {
  double width = 0.0;
  double height = 0.0;
};

constexpr double kLegendOffsetX = 0.012;  // from the viewport edge, viewport coordinates
constexpr double kLegendOffsetY = 0.03;
constexpr double kLegendTextScale = 0.9;
constexpr double kLegendTextSpacing = 2.0;
constexpr double kLegendTextOffset = 0.8;
constexpr int kLegendRowsPerColumn = 5;
constexpr double kMinDataFraction = 0.4;

// Draws `legend` at `position`, or when `measure_only`, draws it in the background colour
// without box or line samples (invisible on the blank page) to learn its size.
LegendBox CallLegend(const Legend& legend, PLINT position, double sample_width, bool measure_only) {
  const PLINT n = static_cast<PLINT>(legend.text.size());
  const PLINT columns = (n + kLegendRowsPerColumn - 1) / kLegendRowsPerColumn;
  const PLINT rows = (n + columns - 1) / columns;
  std::vector<const char*> text;
  for (const std::string& t : legend.text) text.push_back(t.c_str());
  const std::vector<PLINT> options(n, measure_only ? PL_LEGEND_NONE : PL_LEGEND_LINE);
  const std::vector<PLINT> text_colours(n, measure_only ? kBackground : kForeground);
  const std::vector<PLFLT> widths(n, kSeriesWidth);
  PLFLT width = 0.0, height = 0.0;
  pllegend(&width, &height, measure_only ? 0 : PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           position | PL_POSITION_INSIDE | PL_POSITION_VIEWPORT, kLegendOffsetX, kLegendOffsetY,
           sample_width, kBackground, kLegendFrame, 1, rows, columns, n, options.data(),
           kLegendTextOffset, kLegendTextScale, kLegendTextSpacing, 0.0, text_colours.data(),
           text.data(), nullptr, nullptr, nullptr, nullptr, legend.colours.data(),
           legend.styles.data(), widths.data(), nullptr, nullptr, nullptr, nullptr);
  return {width, height};
}

// Per-panel plan: windows and legend placement.
struct PanelPlan {
  Window x, y;
  AxisFormat y_format;
  Range y_data;  // plottable y values and reference levels
  Legend legend;
  LegendBox legend_box;
  PLINT legend_position = PL_POSITION_TOP | PL_POSITION_RIGHT;
};

// Whether anything drawn in `panel` would fall under a legend box at `position`.
bool LegendCoversData(const PlotPanel& panel, const PanelPlan& plan, PLINT position) {
  const double gap = 0.01;  // extra clearance, viewport coordinates
  const double w = plan.legend_box.width + 2 * gap, h = plan.legend_box.height + 2 * gap;
  const double u0 =
      (position & PL_POSITION_LEFT) ? kLegendOffsetX - gap : 1.0 - kLegendOffsetX + gap - w;
  const double v0 =
      (position & PL_POSITION_BOTTOM) ? kLegendOffsetY - gap : 1.0 - kLegendOffsetY + gap - h;
  const double xs = plan.x.hi - plan.x.lo, ys = plan.y.hi - plan.y.lo;
  const double bx0 = plan.x.lo + u0 * xs, bx1 = plan.x.lo + (u0 + w) * xs;
  const double by0 = plan.y.lo + v0 * ys, by1 = plan.y.lo + (v0 + h) * ys;
  for (double level : panel.reference_levels) {
    if (Plottable(level) && level >= by0 && level <= by1) return true;
  }
  bool covered = false;
  for (const PlotSeries& s : panel.series) {
    ForEachPiece(
        s,
        [&](double x0, double y0, double x1, double y1) {
          covered = covered || SegmentMeetsBox(x0, y0, x1, y1, bx0, bx1, by0, by1);
        },
        [&](double x, double y) {
          covered = covered || (x >= bx0 && x <= bx1 && y >= by0 && y <= by1);
        });
    if (covered) return true;
  }
  return false;
}

// Picks a free corner for the legend; when every corner has data under it, raises the top of
// the y window so the data stays below a top-right legend.
void PlaceLegend(const PlotPanel& panel, PanelPlan& plan) {
  const PLINT corners[] = {PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
                           PL_POSITION_BOTTOM | PL_POSITION_RIGHT,
                           PL_POSITION_BOTTOM | PL_POSITION_LEFT};
  for (PLINT corner : corners) {
    if (!LegendCoversData(panel, plan, corner)) {
      plan.legend_position = corner;
      return;
    }
  }
  plan.legend_position = corners[0];
  if (plan.y_data.empty) return;
  // Data may take up this fraction of the window height from the bottom (at least
  // kMinDataFraction, so a very tall legend overlaps rather than squashing the data flat).
  const double fraction =
      std::max(kMinDataFraction, 1.0 - kLegendOffsetY - plan.legend_box.height - 0.04);
  const double top = plan.y_data.hi;
  plan.y.hi = plan.y.lo + (top - plan.y.lo) / fraction;
}

// The stream this call draws on. Made current on construction; on destruction ended (which
// also closes the output file once plinit has run) and the caller's stream restored.
class Stream {
 public:
  explicit Stream(const std::string& path) {
    plgstrm(&previous_);
    plmkstrm(&id_);
    if (id_ < 0) {
      plsstrm(previous_);
      throw std::runtime_error(path + ": PLplot has no free stream");
    }
  }
  ~Stream() {
    plsstrm(id_);
    plend1();
    plsstrm(previous_);
  }
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

 private:
  PLINT previous_ = 0;
  PLINT id_ = -1;
};

bool DeviceAvailable(const char* name) {
  std::vector<const char*> menus(256), devices(256);
  const char** menus_ptr = menus.data();
  const char** devices_ptr = devices.data();
  int count = static_cast<int>(devices.size());
  plgFileDevs(&menus_ptr, &devices_ptr, &count);
  for (int i = 0; i < count; ++i) {
    if (devices[i] != nullptr && std::strcmp(devices[i], name) == 0) return true;
  }
  return false;
}

void Validate(const Figure& figure) {
  if (figure.panels.empty()) throw std::invalid_argument("figure has no panel");
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const PlotPanel& panel = figure.panels[p];
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
      const PlotSeries& s = panel.series[i];
      if (s.x.size() != s.y.size()) {
        throw std::invalid_argument("panel " + std::to_string(p) + " series " + std::to_string(i) +
                                    " (\"" + s.label + "\"): " + std::to_string(s.x.size()) +
                                    " x values but " + std::to_string(s.y.size()) + " y values");
      }
    }
  }
  if (figure.width_px < kMinPixels || figure.width_px > kMaxPixels ||
      figure.height_px < kMinPixels || figure.height_px > kMaxPixels) {
    throw std::invalid_argument("figure size " + std::to_string(figure.width_px) + "x" +
                                std::to_string(figure.height_px) + " px is outside " +
                                std::to_string(kMinPixels) + ".." + std::to_string(kMaxPixels));
  }
}

// Reads the file back: non-empty, PNG signature first, IEND chunk last.
void CheckWritten(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": PNG was not written (cannot reopen the file)");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (bytes.empty()) throw std::runtime_error(path + ": PNG was not written (file is empty)");
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kIend[8] = {'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  if (bytes.size() < 8 + 12 || !std::equal(kSignature, kSignature + 8, bytes.begin()) ||
      !std::equal(kIend, kIend + 8, bytes.end() - 8)) {
    throw std::runtime_error(path + ": PNG was not written completely (" +
                             std::to_string(bytes.size()) + " bytes)");
  }
}

std::mutex& PlplotMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

void WriteFigurePng(const Figure& figure, const std::string& path) {
  Validate(figure);
  std::lock_guard<std::mutex> lock(PlplotMutex());

  static const char kDevice[] = "pngcairo";
  if (!DeviceAvailable(kDevice)) {
    throw std::runtime_error(path + ": PLplot device \"" + kDevice +
                             "\" is not available (is plplot-driver-cairo installed?)");
  }

  // ---- Plan: shared x window, per-panel y windows and legend contents.
  const std::size_t n_panels = figure.panels.size();
  Range x_data;
  std::vector<PanelPlan> plans(n_panels);
  for (std::size_t p = 0; p < n_panels; ++p) {
    const PlotPanel& panel = figure.panels[p];
    PanelPlan& plan = plans[p];
    for (double level : panel.reference_levels) plan.y_data.Add(level);
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
      const PlotSeries& s = panel.series[i];
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (Plottable(s.x[k]) && Plottable(s.y[k])) {
          x_data.Add(s.x[k]);
          plan.y_data.Add(s.y[k]);
        }
      }
      if (!s.label.empty()) {
        plan.legend.text.push_back(Escape(s.label));
        plan.legend.colours.push_back(SeriesColour(i));
        plan.legend.styles.push_back(SeriesStyle(i));
      }
    }
    plan.y = Pad(plan.y_data, kYMargin);
  }
  const Window x_window = Pad(x_data, kXMargin);
  for (PanelPlan& plan : plans) plan.x = x_window;

  // ---- Layout in pixels; text scales with the image. Label widths are estimated at 0.64
  // character heights a character (DejaVu Sans digits).
  const double char_px = std::max(9.0, 0.021 * std::min(figure.width_px, figure.height_px));
  const bool has_title = !figure.title.empty();
  const double top = (has_title ? 3.2 : 1.5) * char_px;
  const double bottom = (figure.x_label.empty() ? 3.0 : 4.6) * char_px;
  const double gap = 1.6 * char_px;
  const double panel_h =
      (figure.height_px - top - bottom - gap * static_cast<double>(n_panels - 1)) /
      static_cast<double>(n_panels);
  if (panel_h < 2.5 * char_px) {
    throw std::invalid_argument(std::to_string(n_panels) + " panels do not fit in a height of " +
                                std::to_string(figure.height_px) + " px");
  }
  const int y_ticks = std::clamp(static_cast<int>(panel_h / (2.2 * char_px)), 2, 8);
  std::size_t y_label_chars = 1;
  for (PanelPlan& plan : plans) {
    plan.y_format = ChooseFormat(plan.y, y_ticks);
    y_label_chars = std::max(y_label_chars, LongestLabel(plan.y, plan.y_format));
    // Labels after the most PlaceLegend can add above the data.
    const Window raised{plan.y.lo, plan.y.lo + (plan.y.hi - plan.y.lo) / kMinDataFraction};
    y_label_chars = std::max(y_label_chars, LongestLabel(raised, ChooseFormat(raised, y_ticks)));
  }
  const double y_title_disp = 2.0 + 0.64 * static_cast<double>(y_label_chars);  // in characters
  const double left = (y_title_disp + 1.2) * char_px, right = 2.5 * char_px;
  const double panel_w = figure.width_px - left - right;
  if (panel_w < 8.0 * char_px) {
    throw std::invalid_argument("panels with these tick labels do not fit in a width of " +
                                std::to_string(figure.width_px) + " px");
  }
  TickLabels tick_labels;
  for (int x_ticks = 8; x_ticks >= 2; --x_ticks) {  // as many x ticks as fit
    tick_labels.x = ChooseFormat(x_window, x_ticks);
    const double intervals = 2.0 * (0.5 * x_window.hi - 0.5 * x_window.lo) / tick_labels.x.step;
    const double label_px =
        (0.64 * static_cast<double>(LongestLabel(x_window, tick_labels.x)) + 2.0) * char_px;
    if (intervals * label_px <= panel_w) break;
  }

  PLINT error_code = 0;
  char error_message[2048] = "";
  {
    Stream stream(path);
    // Open the output before PLplot sees it (see the notes at the top).
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) {
      throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
    }
    plsError(&error_code, error_message);
    plsdev(kDevice);
    plspage(0.0, 0.0, figure.width_px, figure.height_px, 0, 0);
    plspause(0);
    plsfam(0, 0, 0);
    plscmap0n(static_cast<PLINT>(kPalette.size()));
    for (std::size_t i = 0; i < kPalette.size(); ++i) {
      plscol0(static_cast<PLINT>(i), kPalette[i][0], kPalette[i][1], kPalette[i][2]);
    }
    plsfile(file);  // plend1 (in ~Stream) closes it from here on
    plinit();
    pladv(0);

    // PLplot positions in mm (the cairo driver works at 72 dpi).
    PLFLT page_x0, page_x1, page_y0, page_y1;
    plgspa(&page_x0, &page_x1, &page_y0, &page_y1);
    const double mm_x = (page_x1 - page_x0) / figure.width_px;  // mm per pixel
    const double mm_y = (page_y1 - page_y0) / figure.height_px;
    const double page_h = page_y1 - page_y0;
    plschr(char_px * mm_y, 1.0);
    plslabelfunc(LabelTick, &tick_labels);
    auto set_viewport = [&](std::size_t p) {
      const double y1 = page_h - (top + static_cast<double>(p) * (panel_h + gap)) * mm_y;
      plsvpa(left * mm_x, (left + panel_w) * mm_x, y1 - panel_h * mm_y, y1);
      plwind(plans[p].x.lo, plans[p].x.hi, plans[p].y.lo, plans[p].y.hi);
      tick_labels.y = plans[p].y_format;
    };
    const double sample_width = 2.5 * char_px / panel_w;  // legend line samples

    // Measure each legend invisibly on the still blank page, then choose where it goes.
    for (std::size_t p = 0; p < n_panels; ++p) {
      if (plans[p].legend.Empty()) continue;
      set_viewport(p);
      plans[p].legend_box =
          CallLegend(plans[p].legend, PL_POSITION_TOP | PL_POSITION_RIGHT, sample_width,
                     /*measure_only=*/true);
      PlaceLegend(figure.panels[p], plans[p]);
      plans[p].y_format = ChooseFormat(plans[p].y, y_ticks);  // the window may have grown
    }

    for (std::size_t p = 0; p < n_panels; ++p) {
      const PlotPanel& panel = figure.panels[p];
      const bool bottom_panel = p + 1 == n_panels;
      set_viewport(p);

      plcol0(kGrid);
      plwidth(kGridWidth);
      plbox("g", tick_labels.x.step, 0, "g", tick_labels.y.step, 0);

      // Reference levels: dashed, under the data.
      const PLINT mark = 4000, space = 2500;  // micrometres
      plstyl(1, &mark, &space);
      plcol0(kReference);
      plwidth(kReferenceWidth);
      for (double level : panel.reference_levels) {
        if (!Plottable(level)) continue;
        const PLFLT xs[2] = {plans[p].x.lo, plans[p].x.hi};
        const PLFLT ys[2] = {level, level};
        plline(2, xs, ys);
      }
      plstyl(0, nullptr, nullptr);

      plwidth(kSeriesWidth);
      for (std::size_t i = 0; i < panel.series.size(); ++i) {
        plcol0(SeriesColour(i));
        pllsty(SeriesStyle(i));
        DrawSeries(panel.series[i]);
      }
      pllsty(1);

      plcol0(kForeground);
      plwidth(kAxisWidth);
      plbox(bottom_panel ? "bcnsto" : "bcst", tick_labels.x.step, 0, "bcnstvo", tick_labels.y.step,
            0);
      plmtex("l", y_title_disp, 0.5, 0.5, Escape(panel.y_label).c_str());
      if (bottom_panel && !figure.x_label.empty()) {
        plmtex("b", 3.0, 0.5, 0.5, Escape(figure.x_label).c_str());
      }
      if (p == 0 && has_title) {
        plschr(0.0, 1.2);
        plmtex("t", 1.0, 0.5, 0.5, Escape(figure.title).c_str());
        plschr(0.0, 1.0);
      }

      if (!plans[p].legend.Empty()) {
        CallLegend(plans[p].legend, plans[p].legend_position, sample_width,
                   /*measure_only=*/false);
      }
    }
  }  // ~Stream: pngcairo writes the PNG at the end of the page and closes the file.

  if (error_code != 0) {
    std::string message = error_message;
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
      message.pop_back();
    }
    throw std::runtime_error(path + ": PLplot: " + message);
  }
  CheckWritten(path);
}

}  // namespace hoverguard
