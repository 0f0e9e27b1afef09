#include "apps/exit_codes.h"

#include <stdexcept>

#include "src/output/output_error.h"

namespace hoverguard::exit_codes {

int ExitCodeFor(const std::exception& e) {
  if (dynamic_cast<const OutputError*>(&e) != nullptr) return kOutputFailed;
  if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) return kBadInput;
  if (dynamic_cast<const std::runtime_error*>(&e) != nullptr) return kBadInput;
  return kInternalError;
}

}  // namespace hoverguard::exit_codes
