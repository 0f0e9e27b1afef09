#include "src/mission/stick_profile_csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxProfileBytes = 16u << 20;
const char* const kColumns[4] = {"t", "vx", "vy", "vz"};

std::string Trim(const std::string& s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const std::size_t last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(Trim(line.substr(begin, comma == std::string::npos ? std::string::npos
                                                                       : comma - begin)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return cells;
}

// A cell as it reads in a message: printable, at most 40 characters, quoted.
std::string Show(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (out.size() >= 40) { out += "..."; break; }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) out += c;
    else { char hex[8]; std::snprintf(hex, sizeof(hex), "\\x%02x", u); out += hex; }
  }
  return "\"" + out + "\"";
}

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  // The shortest form that reads back the same.
  for (int precision = 1; precision <= 17; ++precision) {
    char shorter[32];
    std::snprintf(shorter, sizeof(shorter), "%.*g", precision, value);
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return buffer;
}

// A decimal number: [+-] digits [. digits] [e [+-] digits]; nothing else (no nan, inf, hex).
bool ParseDecimal(const std::string& text, double* value) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < n && text[i] >= '0' && text[i] <= '9') { ++i; ++digits; }
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && text[i] >= '0' && text[i] <= '9') { ++i; ++digits; }
  }
  if (digits == 0) return false;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < n && text[i] >= '0' && text[i] <= '9') { ++i; ++exponent_digits; }
    if (exponent_digits == 0) return false;
  }
  if (i != n) return false;
  *value = std::strtod(text.c_str(), nullptr);
  return true;
}

}  // namespace

StickProfileCsvError::StickProfileCsvError(const std::string& file, int line,
                                           const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         message),
      file_(file),
      message_(message),
      line_(line) {}

void ParseStickProfileCsv(const std::string& text, const std::string& source, std::vector<double>* t,
                          std::vector<Eigen::Vector3d>* v) {
  std::vector<double> times;
  std::vector<Eigen::Vector3d> sticks;
  bool header_seen = false;
  int header_line = 0;
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> cells = SplitCells(line);
    if (!header_seen) {
      const bool ok = cells.size() == 4 && cells[0] == kColumns[0] && cells[1] == kColumns[1] &&
                      cells[2] == kColumns[2] && cells[3] == kColumns[3];
      if (!ok) {
        throw StickProfileCsvError(source, number,
                                   "header = " + Show(trimmed) + ": expected exactly t,vx,vy,vz");
      }
      header_seen = true;
      header_line = number;
      continue;
    }
    if (cells.size() != 4) {
      throw StickProfileCsvError(source, number,
                                 "expected 4 columns (t,vx,vy,vz), found " +
                                     std::to_string(cells.size()) + " in " + Show(trimmed));
    }
    double values[4];
    for (int c = 0; c < 4; ++c) {
      if (!ParseDecimal(cells[c], &values[c])) {
        throw StickProfileCsvError(source, number,
                                   std::string(kColumns[c]) + " = " + Show(cells[c]) +
                                       ": expected a decimal number");
      }
      if (!std::isfinite(values[c])) {
        throw StickProfileCsvError(source, number,
                                   std::string(kColumns[c]) + " = " + Show(cells[c]) +
                                       ": must be a finite number");
      }
    }
    if (values[0] < 0) {
      throw StickProfileCsvError(source, number,
                                 "t = " + Format(values[0]) + ": must be >= 0 (a mission starts at t = 0)");
    }
    if (!times.empty() && !(values[0] > times.back())) {
      throw StickProfileCsvError(source, number,
                                 "t = " + Format(values[0]) + ": must be > the previous t = " +
                                     Format(times.back()) + " (strictly increasing)");
    }
    times.push_back(values[0]);
    sticks.emplace_back(values[1], values[2], values[3]);
  }
  if (!header_seen) {
    throw StickProfileCsvError(source, 0, "empty: expected a header t,vx,vy,vz and at least one sample");
  }
  if (times.empty()) {
    throw StickProfileCsvError(source, header_line, "no samples after the header t,vx,vy,vz");
  }
  *t = std::move(times);
  *v = std::move(sticks);
}

void LoadStickProfileCsv(const std::string& path, std::vector<double>* t,
                         std::vector<Eigen::Vector3d>* v) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw StickProfileCsvError(path, 0, "no such file");
  if (!fs::is_regular_file(status)) throw StickProfileCsvError(path, 0, "not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw StickProfileCsvError(path, 0, "cannot be read: " + error.message());
  if (bytes > kMaxProfileBytes) {
    throw StickProfileCsvError(path, 0, std::to_string(bytes) + " bytes, more than a profile's limit of " +
                                            std::to_string(kMaxProfileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StickProfileCsvError(path, 0, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw StickProfileCsvError(path, 0, "read error");
  ParseStickProfileCsv(text.str(), path, t, v);
}

}  // namespace hoverguard
