#pragma once
// Height grids stored as grayscale images: PGM (binary P5 or ASCII P2, 8 or 16 bit) and PNG
// (grayscale, 8 or 16 bit, read with libpng; no gamma or colour conversion, the stored integers
// as they are). libpng stays inside grid_image.cc.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace hoverguard {

// A grid file that cannot be used: unreadable, not a PGM or PNG, a colour image, truncated, too
// large. The message starts with the file's path.
class GridImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GridImage {
  int rows = 0;                       // image height: rows[0] is the image's top row
  int columns = 0;                    // image width
  std::uint32_t max_value = 0;        // 255 or 65535 for PNG; the header's maxval for PGM
  std::string format;                 // "PGM P5 16-bit", "PNG 8-bit", ...
  std::vector<std::uint16_t> values;  // rows * columns, row-major (row r at r * columns)
};

// At most this many samples (2048 x 2048): refused from the header, before any allocation.
constexpr std::int64_t kMaxGridSamples = std::int64_t{1} << 22;

// Reads `file` by its content (PNG by its signature, PGM by "P5"/"P2"), whatever its extension.
// Throws GridImageError.
GridImage ReadGridImage(const std::string& file);

}  // namespace hoverguard
