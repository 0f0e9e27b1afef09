#include "src/world/grid_image.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

class GridFiles : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  // A PNG of `colour` type and `depth` bits with samples row-major (one channel value each;
  // for RGB the value is repeated on the three channels).
  std::string WritePng(const std::string& name, int columns, int rows, int depth, int colour,
                       const std::vector<unsigned>& samples) {
    const std::string path = (dir_ / name).string();
    FILE* file = std::fopen(path.c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, file);
    png_set_IHDR(png, info, columns, rows, depth, colour, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    const int channels = colour == PNG_COLOR_TYPE_RGB ? 3 : 1;
    for (int r = 0; r < rows; ++r) {
      std::vector<unsigned char> row;
      for (int c = 0; c < columns; ++c) {
        for (int k = 0; k < channels; ++k) {
          const unsigned v = samples[r * columns + c];
          if (depth == 16) row.push_back(static_cast<unsigned char>(v >> 8));
          row.push_back(static_cast<unsigned char>(v & 0xff));
        }
      }
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return path;
  }

  std::string Error(const std::string& path) {
    try {
      ReadGridImage(path);
    } catch (const GridImageError& e) {
      return e.what();
    }
    return "(no error)";
  }

  const testing::ScratchDir scratch_{"grid"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(GridFiles, BinaryPgmSixteenAndEightBit) {
  // 3 columns x 2 rows, maxval 1000: big-endian 16-bit samples.
  std::string bytes = "P5\n# a comment\n3 2\n1000\n";
  for (unsigned v : {0u, 1u, 256u, 999u, 1000u, 513u}) {
    bytes += static_cast<char>(v >> 8);
    bytes += static_cast<char>(v & 0xff);
  }
  const GridImage image = ReadGridImage(Write("a.pgm", bytes));
  EXPECT_EQ(image.columns, 3);
  EXPECT_EQ(image.rows, 2);
  EXPECT_EQ(image.max_value, 1000u);
  EXPECT_EQ(image.format, "PGM P5 16-bit");
  EXPECT_EQ(image.values, (std::vector<std::uint16_t>{0, 1, 256, 999, 1000, 513}));
  const GridImage small = ReadGridImage(Write("b.pgm", std::string("P5 2 2 255 ") + "\x01\x02\xfe\xff"));
  EXPECT_EQ(small.format, "PGM P5 8-bit");
  EXPECT_EQ(small.values, (std::vector<std::uint16_t>{1, 2, 254, 255}));
}

TEST_F(GridFiles, AsciiPgm) {
  const GridImage image = ReadGridImage(Write("a.pgm", "P2\n2 3\n# maxval next\n65535\n0 65535\n7 8\n9 10\n"));
  EXPECT_EQ(image.format, "PGM P2 16-bit");
  EXPECT_EQ(image.rows, 3);
  EXPECT_EQ(image.values, (std::vector<std::uint16_t>{0, 65535, 7, 8, 9, 10}));
}

TEST_F(GridFiles, GrayscalePngSixteenAndEightBitAreTheStoredIntegers) {
  const GridImage wide = ReadGridImage(
      WritePng("a.png", 2, 2, 16, PNG_COLOR_TYPE_GRAY, {0, 300, 65535, 40000}));
  EXPECT_EQ(wide.format, "PNG 16-bit");
  EXPECT_EQ(wide.max_value, 65535u);
  EXPECT_EQ(wide.values, (std::vector<std::uint16_t>{0, 300, 65535, 40000}));
  const GridImage narrow = ReadGridImage(WritePng("b.png", 3, 1, 8, PNG_COLOR_TYPE_GRAY, {5, 128, 255}));
  EXPECT_EQ(narrow.format, "PNG 8-bit");
  EXPECT_EQ(narrow.max_value, 255u);
  EXPECT_EQ(narrow.values, (std::vector<std::uint16_t>{5, 128, 255}));
}

TEST_F(GridFiles, UnusableFilesAreRefusedNamingTheFileAndTheReason) {
  const std::string rgb = WritePng("rgb.png", 2, 2, 8, PNG_COLOR_TYPE_RGB, {1, 2, 3, 4});
  EXPECT_EQ(Error(rgb), rgb + ": PNG: colour type RGB: a height grid must be a grayscale PNG without "
                              "alpha, 8 or 16 bit");
  // A PNG cut in half.
  const std::string whole = WritePng("whole.png", 64, 64, 16, PNG_COLOR_TYPE_GRAY,
                                     std::vector<unsigned>(64 * 64, 12345));
  std::string bytes;
  {
    std::ifstream in(whole, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = Write("cut.png", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(Error(cut).find(cut + ": PNG: "), std::string::npos) << Error(cut);
  struct Case {
    std::string name, bytes, reason;
  };
  for (const Case& c : std::vector<Case>{
           {"short.pgm", std::string("P5 3 2 255 ") + "\x01\x02", "PGM: truncated: 3 x 2 samples of 1 bytes need 6 bytes after the header, the file has 2"},
           {"long.pgm", std::string("P5 1 1 255 ") + "\x01\x02", "PGM: 1 bytes after the raster"},
           {"over.pgm", "P2 2 1 100 5 101", "PGM: sample 1 (row 0, column 1) = 101 exceeds maxval 100"},
           {"maxval.pgm", "P2 1 1 70000 5", "PGM: maxval 70000: must be in [1, 65535]"},
           {"text.pgm", "P2 2 1 100 5 x", "PGM: sample 1 of 2: not a number"},
           {"ends.pgm", "P2 2 1 100 5", "PGM: sample 1 of 2: missing (file ends)"},
           {"huge.pgm", "P5 100000 100000 255 ", "image of 100000 x 100000 pixels, more than the limit of 4194304 samples"},
           {"zero.pgm", "P5 0 4 255 ", "image of 0 x 4 pixels"},
           {"colour.ppm", "P6 1 1 255 abc", "a Netpbm P6 file: a height grid must be a grayscale PGM"},
           {"grid.txt", "1 2 3\n4 5 6\n", "neither a PNG nor a PGM (P5/P2) file"},
           {"empty.pgm", "", "empty file"},
       }) {
    const std::string path = Write(c.name, c.bytes);
    EXPECT_EQ(Error(path).rfind(path + ": " + c.reason, 0), 0u) << Error(path);
  }
  EXPECT_EQ(Error((dir_ / "missing.png").string()), (dir_ / "missing.png").string() + ": no such file");
}

}  // namespace
}  // namespace hoverguard
