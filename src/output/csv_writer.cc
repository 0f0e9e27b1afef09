#include "src/output/csv_writer.h"

#include <cstdio>
#include <stdexcept>

namespace hoverguard {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns.size()), out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
  out_ << '\n';
}

void CsvWriter::WriteRow(const std::vector<double>& values) {
  if (values.size() != columns_) {
    throw std::invalid_argument(path_ + ": row of " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_) + " columns");
  }
  char buffer[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), "%.10g", values[i]);
    if (i) out_ << ',';
    out_ << buffer;
  }
  out_ << '\n';
}

void CsvWriter::Close() {
  out_.flush();
  out_.close();
  if (out_.fail()) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace hoverguard
