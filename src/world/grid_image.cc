#include "src/world/grid_image.h"

#include <cctype>
#include <csetjmp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <png.h>

#include "src/world/file_status.h"

namespace hoverguard {
namespace {

constexpr std::uintmax_t kMaxGridFileBytes = 64u << 20;

[[noreturn]] void Fail(const std::string& file, const std::string& reason) {
  throw GridImageError(file + ": " + reason);
}

void CheckSize(const std::string& file, std::int64_t columns, std::int64_t rows) {
  if (columns < 1 || rows < 1) {
    Fail(file, "image of " + std::to_string(columns) + " x " + std::to_string(rows) + " pixels");
  }
  if (columns * rows > kMaxGridSamples) {
    Fail(file, "image of " + std::to_string(columns) + " x " + std::to_string(rows) +
                   " pixels, more than the limit of " + std::to_string(kMaxGridSamples) +
                   " samples (crop or resample it)");
  }
}

// ---- PGM (Netpbm): "P5" or "P2", width, height, maxval, separated by whitespace and
// '#' comments; then one whitespace character and the samples (P5: 1 byte each for maxval < 256,
// else 2 bytes big-endian; P2: decimal numbers). ----

struct PgmCursor {
  const std::string& file;
  const std::string& bytes;
  std::size_t pos = 2;

  void SkipSpaceAndComments() {
    while (pos < bytes.size()) {
      const char c = bytes[pos];
      if (c == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n' && bytes[pos] != '\r') ++pos;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++pos;
      } else {
        break;
      }
    }
  }

  // A decimal number of at most 9 digits; `what` names it in the message.
  std::int64_t Number(const std::string& what) {
    SkipSpaceAndComments();
    const std::size_t start = pos;
    std::int64_t value = 0;
    while (pos < bytes.size() && bytes[pos] >= '0' && bytes[pos] <= '9' && pos - start < 10) {
      value = 10 * value + (bytes[pos] - '0');
      ++pos;
    }
    if (pos == start) {
      Fail(file, "PGM: " + what + (pos >= bytes.size() ? ": missing (file ends)" : ": not a number"));
    }
    if (pos - start >= 10) Fail(file, "PGM: " + what + ": more than 9 digits");
    return value;
  }
};

GridImage ReadPgm(const std::string& file, const std::string& bytes) {
  const bool binary = bytes[1] == '5';
  PgmCursor cursor{file, bytes};
  GridImage image;
  const std::int64_t columns = cursor.Number("width");
  const std::int64_t rows = cursor.Number("height");
  const std::int64_t max_value = cursor.Number("maxval");
  CheckSize(file, columns, rows);
  if (max_value < 1 || max_value > 65535) {
    Fail(file, "PGM: maxval " + std::to_string(max_value) + ": must be in [1, 65535]");
  }
  image.columns = static_cast<int>(columns);
  image.rows = static_cast<int>(rows);
  image.max_value = static_cast<std::uint32_t>(max_value);
  const std::size_t count = static_cast<std::size_t>(columns * rows);
  const int sample_bytes = max_value < 256 ? 1 : 2;
  image.format = std::string("PGM ") + (binary ? "P5 " : "P2 ") +
                 std::to_string(8 * sample_bytes) + "-bit";
  image.values.resize(count);
  auto check = [&](std::int64_t value, std::size_t k) {
    if (value > max_value) {
      Fail(file, "PGM: sample " + std::to_string(k) + " (row " + std::to_string(k / columns) +
                     ", column " + std::to_string(k % columns) + ") = " + std::to_string(value) +
                     " exceeds maxval " + std::to_string(max_value));
    }
    image.values[k] = static_cast<std::uint16_t>(value);
  };
  if (binary) {
    // Exactly one whitespace character after maxval, then the raster.
    if (cursor.pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[cursor.pos]))) {
      Fail(file, "PGM: no whitespace after maxval");
    }
    const std::size_t start = cursor.pos + 1;
    const std::size_t needed = count * static_cast<std::size_t>(sample_bytes);
    const std::size_t have = bytes.size() - start;
    if (have < needed) {
      Fail(file, "PGM: truncated: " + std::to_string(columns) + " x " + std::to_string(rows) +
                     " samples of " + std::to_string(sample_bytes) + " bytes need " +
                     std::to_string(needed) + " bytes after the header, the file has " +
                     std::to_string(have));
    }
    if (have > needed) {
      Fail(file, "PGM: " + std::to_string(have - needed) +
                     " bytes after the raster (one image per file)");
    }
    const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data()) + start;
    for (std::size_t k = 0; k < count; ++k) {
      const std::int64_t value = sample_bytes == 1 ? data[k] : (data[2 * k] << 8) | data[2 * k + 1];
      check(value, k);
    }
  } else {
    for (std::size_t k = 0; k < count; ++k) {
      check(cursor.Number("sample " + std::to_string(k) + " of " + std::to_string(count)), k);
    }
    cursor.SkipSpaceAndComments();
    if (cursor.pos != bytes.size()) Fail(file, "PGM: text after the last sample");
  }
  return image;
}

// ---- PNG, with libpng's classic interface. Its errors longjmp back to ReadPng; everything that
// must survive that lives in PngState (reached through a pointer libpng holds). ----

struct PngState {
  const std::string* bytes = nullptr;
  std::size_t pos = 0;
  std::string error;
  GridImage image;
  std::vector<png_bytep> row_pointers;
  std::vector<unsigned char> raster;
};

[[noreturn]] void OnPngError(png_structp png, png_const_charp message) {
  static_cast<PngState*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);  // to ReadPng's setjmp (returning would print the message first)
}

void OnPngWarning(png_structp, png_const_charp) {}

void ReadPngBytes(png_structp png, png_bytep out, png_size_t length) {
  PngState* state = static_cast<PngState*>(png_get_io_ptr(png));
  if (state->pos + length > state->bytes->size()) png_error(png, "file ends early (truncated)");
  std::memcpy(out, state->bytes->data() + state->pos, length);
  state->pos += length;
}

GridImage ReadPng(const std::string& file, const std::string& bytes) {
  PngState state;
  state.bytes = &bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, OnPngError, OnPngWarning);
  if (png == nullptr) Fail(file, "PNG: libpng could not start");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    Fail(file, "PNG: libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    Fail(file, "PNG: " + (state.error.empty() ? std::string("unreadable") : state.error));
  }
  png_set_read_fn(png, &state, ReadPngBytes);
  png_set_user_limits(png, 1u << 16, 1u << 16);
  png_read_info(png, info);
  const png_uint_32 columns = png_get_image_width(png, info);
  const png_uint_32 rows = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info);
  const int colour = png_get_color_type(png, info);
  if (colour != PNG_COLOR_TYPE_GRAY) {
    state.error = std::string("colour type ") +
                  (colour == PNG_COLOR_TYPE_RGB         ? "RGB"
                   : colour == PNG_COLOR_TYPE_RGBA      ? "RGBA"
                   : colour == PNG_COLOR_TYPE_PALETTE   ? "palette"
                   : colour == PNG_COLOR_TYPE_GRAY_ALPHA ? "gray + alpha"
                                                         : "unknown") +
                  ": a height grid must be a grayscale PNG without alpha, 8 or 16 bit";
    png_error(png, state.error.c_str());
  }
  if (depth != 8 && depth != 16) {
    state.error = "bit depth " + std::to_string(depth) + ": must be 8 or 16";
    png_error(png, state.error.c_str());
  }
  if (static_cast<std::int64_t>(columns) * rows > kMaxGridSamples) {
    state.error = "image of " + std::to_string(columns) + " x " + std::to_string(rows) +
                  " pixels, more than the limit of " + std::to_string(kMaxGridSamples) +
                  " samples (crop or resample it)";
    png_error(png, state.error.c_str());
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  state.raster.resize(row_bytes * rows);
  state.row_pointers.resize(rows);
  for (png_uint_32 r = 0; r < rows; ++r) state.row_pointers[r] = state.raster.data() + r * row_bytes;
  png_read_image(png, state.row_pointers.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);

  GridImage& image = state.image;
  image.columns = static_cast<int>(columns);
  image.rows = static_cast<int>(rows);
  image.max_value = depth == 16 ? 65535u : 255u;
  image.format = "PNG " + std::to_string(depth) + "-bit";
  image.values.resize(static_cast<std::size_t>(columns) * rows);
  for (png_uint_32 r = 0; r < rows; ++r) {
    const unsigned char* row = state.row_pointers[r];
    for (png_uint_32 c = 0; c < columns; ++c) {
      image.values[r * columns + c] = static_cast<std::uint16_t>(
          depth == 16 ? (row[2 * c] << 8) | row[2 * c + 1] : row[c]);  // PNG: big-endian
    }
  }
  CheckSize(file, columns, rows);
  return std::move(state.image);
}

}  // namespace

GridImage ReadGridImage(const std::string& file) {
  const std::string unreadable = UnreadableFileReason(file);
  if (!unreadable.empty()) Fail(file, unreadable);
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) Fail(file, "cannot be read: " + error.message());
  if (size == 0) Fail(file, "empty file");
  if (size > kMaxGridFileBytes) {
    Fail(file, std::to_string(size) + " bytes, more than a grid file's limit of " +
                   std::to_string(kMaxGridFileBytes));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail(file, "read error");
  const std::string bytes = text.str();
  static const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngSignature, 8) == 0) return ReadPng(file, bytes);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    return ReadPgm(file, bytes);
  }
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7') {
    Fail(file, std::string("a Netpbm P") + bytes[1] +
                   " file: a height grid must be a grayscale PGM (P5 or P2)");
  }
  Fail(file, "neither a PNG nor a PGM (P5/P2) file: a height grid must be a grayscale image");
}

}  // namespace hoverguard
