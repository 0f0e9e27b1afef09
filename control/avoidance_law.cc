#include "control/avoidance_law.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace hoverguard {

double LawParameters::Number(const std::string& key, double default_value) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return default_value;
  used_[key] = true;
  const std::string& text = it->second;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    throw std::invalid_argument(path_ + "." + key + " = '" + text + "': must be a finite number");
  }
  return value;
}

bool LawParameters::Flag(const std::string& key, bool default_value) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return default_value;
  used_[key] = true;
  if (it->second == "true") return true;
  if (it->second == "false") return false;
  throw std::invalid_argument(path_ + "." + key + " = '" + it->second + "': must be true or false");
}

void LawParameters::RequireAllUsed() const {
  for (const auto& [key, value] : values_) {
    if (used_.count(key) == 0) {
      throw std::invalid_argument(path_ + "." + key + " = '" + value +
                                  "': not a parameter of this law");
    }
  }
}

}  // namespace hoverguard
