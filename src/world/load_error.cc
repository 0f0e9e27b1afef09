#include "src/world/load_error.h"

namespace hoverguard {

FileLoadError::FileLoadError(const std::string& file, int line, int column,
                             const std::string& field, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) + ":" + std::to_string(column)
                                          : std::string()) +
                         ": " + message),
      file_(file),
      field_(field),
      line_(line),
      column_(column) {}

}  // namespace hoverguard
