#include "src/output/figure_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

struct PngInfo {
  bool signature = false;
  bool ihdr = false;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t bytes = 0;
};

std::uint32_t BigEndian32(const std::vector<unsigned char>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

// The PNG signature, then the IHDR chunk: length 13, "IHDR", width, height (big-endian).
PngInfo ReadPng(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
  PngInfo info;
  info.bytes = b.size();
  if (b.size() < 24) return info;
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  info.signature = std::equal(signature, signature + 8, b.begin());
  info.ihdr =
      BigEndian32(b, 8) == 13 && b[12] == 'I' && b[13] == 'H' && b[14] == 'D' && b[15] == 'R';
  info.width = BigEndian32(b, 16);
  info.height = BigEndian32(b, 20);
  return info;
}

PlotSeries Series(const std::string& label, double t_end, double (*f)(double)) {
  PlotSeries s;
  s.label = label;
  for (int i = 0; i <= 400; ++i) {
    const double t = t_end * i / 400.0;
    s.x.push_back(t);
    s.y.push_back(f(t));
  }
  return s;
}

// Two panels like the paper's figures: distance and sigma against time.
Figure TwoPanelFigure() {
  Figure figure;
  figure.title = "Simulation 1: wall approach";
  figure.x_label = "t [s]";
  PlotPanel d{"d [m]", {}, {1.0, 2.5}};
  d.series.push_back(
      Series("d0 = 5 m", 20.0, [](double t) { return 1.0 + 4.0 * std::exp(-t / 4); }));
  d.series.push_back(
      Series("d0 = 8 m", 20.0, [](double t) { return 2.5 + 5.5 * std::exp(-t / 5); }));
  PlotPanel sigma{"sigma [m/s]", {}, {}};
  sigma.series.push_back(Series("d0 = 5 m", 20.0, [](double t) { return -std::exp(-t / 4); }));
  sigma.series.push_back(
      Series("d0 = 8 m", 20.0, [](double t) { return -1.1 * std::exp(-t / 5); }));
  figure.panels = {d, sigma};
  figure.width_px = 900;
  figure.height_px = 640;
  return figure;
}

class FigureWriterTest : public ::testing::Test {
 protected:
  const testing::ScratchDir scratch_{"figure_writer_test"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(FigureWriterTest, WritesTwoPanelPngOfTheRequestedSize) {
  const Figure figure = TwoPanelFigure();
  const fs::path path = dir_ / "two_panels.png";
  WriteFigurePng(figure, path.string());
  const PngInfo png = ReadPng(path);
  EXPECT_TRUE(png.signature);
  EXPECT_TRUE(png.ihdr);
  EXPECT_EQ(png.width, 900u);
  EXPECT_EQ(png.height, 640u);
  EXPECT_GT(png.bytes, 1000u);
}

TEST_F(FigureWriterTest, RepeatedCallsInOneProcessWork) {
  Figure figure = TwoPanelFigure();
  WriteFigurePng(figure, (dir_ / "first.png").string());
  figure.width_px = 640;
  figure.height_px = 480;
  figure.panels.pop_back();
  WriteFigurePng(figure, (dir_ / "second.png").string());
  figure = TwoPanelFigure();  // default size
  figure.width_px = Figure{}.width_px;
  figure.height_px = Figure{}.height_px;
  WriteFigurePng(figure, (dir_ / "third.png").string());

  const PngInfo first = ReadPng(dir_ / "first.png");
  const PngInfo second = ReadPng(dir_ / "second.png");
  const PngInfo third = ReadPng(dir_ / "third.png");
  EXPECT_TRUE(first.signature && second.signature && third.signature);
  EXPECT_EQ(first.width, 900u);
  EXPECT_EQ(first.height, 640u);
  EXPECT_EQ(second.width, 640u);
  EXPECT_EQ(second.height, 480u);
  EXPECT_EQ(third.width, 1000u);
  EXPECT_EQ(third.height, 700u);
}

TEST_F(FigureWriterTest, UnwritablePathThrowsRuntimeErrorNamingThePath) {
  const std::string path = (dir_ / "no_such_directory" / "figure.png").string();
  try {
    WriteFigurePng(TwoPanelFigure(), path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  // The process and PLplot are still usable afterwards.
  WriteFigurePng(TwoPanelFigure(), (dir_ / "after_error.png").string());
  EXPECT_TRUE(ReadPng(dir_ / "after_error.png").signature);
}

TEST_F(FigureWriterTest, DirectoryAsPathThrowsRuntimeError) {
  EXPECT_THROW(WriteFigurePng(TwoPanelFigure(), dir_.string()), std::runtime_error);
}

TEST_F(FigureWriterTest, MismatchedSeriesThrowsInvalidArgument) {
  Figure figure = TwoPanelFigure();
  figure.panels[1].series[0].y.pop_back();
  const fs::path path = dir_ / "mismatched.png";
  EXPECT_THROW(WriteFigurePng(figure, path.string()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(FigureWriterTest, FigureWithoutPanelThrowsInvalidArgument) {
  Figure figure;
  figure.title = "empty";
  const fs::path path = dir_ / "empty.png";
  EXPECT_THROW(WriteFigurePng(figure, path.string()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(FigureWriterTest, NonFiniteConstantAndEmptyDataArePlotted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Figure figure;
  figure.x_label = "t [s]";
  PlotPanel gaps{"with gaps", {}, {nan, 0.5}};
  gaps.series.push_back({"gappy", {0, 1, 2, 3, 4, 5, 6}, {0.0, nan, 1.0, 2.0, inf, 1.5, -inf}});
  PlotPanel constant{"constant", {}, {}};
  constant.series.push_back({"", {0, 1, 2}, {3.0, 3.0, 3.0}});
  PlotPanel zero{"zero", {}, {}};
  zero.series.push_back({"zero", {0, 1, 2}, {0.0, 0.0, 0.0}});
  PlotPanel nothing{"no data", {}, {}};
  nothing.series.push_back({"all NaN", {nan, 1.0}, {2.0, nan}});
  nothing.series.push_back({"empty", {}, {}});
  figure.panels = {gaps, constant, zero, nothing};
  const fs::path path = dir_ / "degenerate.png";
  WriteFigurePng(figure, path.string());
  const PngInfo png = ReadPng(path);
  EXPECT_TRUE(png.signature);
  EXPECT_EQ(png.width, 1000u);
  EXPECT_EQ(png.height, 700u);
}

// PLplot would strip "%n" from a file name it opens itself (family-file numbering) and would
// write a file named "-" to stdout; the writer must use the path as given.
TEST_F(FigureWriterTest, PathIsUsedLiterally) {
  const fs::path path = dir_ / "figure%n#1.png";
  WriteFigurePng(TwoPanelFigure(), path.string());
  EXPECT_TRUE(ReadPng(path).signature);
  EXPECT_FALSE(fs::exists(dir_ / "figure#1.png"));
}

// Text with PLplot's escape character and many series (colours wrap, legend is tall).
TEST_F(FigureWriterTest, ManySeriesAndEscapeCharacters) {
  Figure figure;
  figure.title = "run #3 (100% done)";
  figure.x_label = "x #";
  PlotPanel panel{"y #u2", {}, {}};
  for (int k = 0; k < 12; ++k) {
    PlotSeries s;
    s.label = "series #" + std::to_string(k);
    for (int i = 0; i < 50; ++i) {
      s.x.push_back(i);
      s.y.push_back(std::sin(0.2 * i + k) + 0.1 * k);
    }
    panel.series.push_back(s);
  }
  figure.panels = {panel};
  const fs::path path = dir_ / "many.png";
  WriteFigurePng(figure, path.string());
  EXPECT_TRUE(ReadPng(path).signature);
}

TEST_F(FigureWriterTest, WritesNothingToStdoutOrStderr) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  WriteFigurePng(TwoPanelFigure(), (dir_ / "quiet.png").string());
  try {
    WriteFigurePng(TwoPanelFigure(), (dir_ / "missing" / "quiet.png").string());
  } catch (const std::runtime_error&) {
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST_F(FigureWriterTest, UnusableSizeThrowsInvalidArgument) {
  Figure figure = TwoPanelFigure();
  figure.width_px = 0;
  EXPECT_THROW(WriteFigurePng(figure, (dir_ / "zero.png").string()), std::invalid_argument);
  figure = TwoPanelFigure();
  figure.height_px = 100;
  figure.panels.resize(12, figure.panels[0]);
  EXPECT_THROW(WriteFigurePng(figure, (dir_ / "crowded.png").string()), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
