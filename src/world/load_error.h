#pragma once
// Bad input in a file hoverguard loads (a world, a mission): the message is
// "file:line:column: field = value: reason", and each part is kept for callers and tests.

#include <stdexcept>
#include <string>

namespace hoverguard {

class FileLoadError : public std::runtime_error {
 public:
  FileLoadError(const std::string& file, int line, int column, const std::string& field,
                const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 1-based; 0 when the error has no position
  int column() const { return column_; }  // 1-based; 0 when the error has no position
  const std::string& field() const { return field_; }  // e.g. "objects[2].scale"; may be empty

 private:
  std::string file_, field_;
  int line_ = 0, column_ = 0;
};

}  // namespace hoverguard
