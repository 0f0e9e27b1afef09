// Fuzz harness: a stick-profile CSV parsed by ParseStickProfileCsv. StickProfileCsvError is the
// only exception it may throw; a profile it accepts must hold what its header promises: equal
// lengths >= 1, t >= 0 strictly increasing, every value finite (src/mission/stick_profile_csv.h).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "src/mission/stick_profile_csv.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> v;
  try {
    hoverguard::ParseStickProfileCsv(text, "fuzz.csv", &t, &v);
  } catch (const hoverguard::StickProfileCsvError&) {
    return 0;
  }
  if (t.empty() || t.size() != v.size()) hoverguard::fuzz::Broken("accepted profile of bad length");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || t[k] < 0 || !v[k].allFinite()) hoverguard::fuzz::Broken("non-finite or negative sample");
    if (k > 0 && !(t[k] > t[k - 1])) hoverguard::fuzz::Broken("t not strictly increasing");
  }
  return 0;
}
