#pragma once
// Numeric CSV tables: a header row, then one row per sample, full double precision.

#include <fstream>
#include <string>
#include <vector>

namespace hoverguard {

class CsvWriter {
 public:
  // Opens `path` for writing and writes the header. Throws std::runtime_error naming the path
  // when it cannot be opened.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);
  // Throws std::invalid_argument when the row's length differs from the header's.
  void WriteRow(const std::vector<double>& values);
  // Flushes and closes; throws std::runtime_error naming the path on an I/O error.
  void Close();

 private:
  std::string path_;
  std::size_t columns_;
  std::ofstream out_;
};

}  // namespace hoverguard
