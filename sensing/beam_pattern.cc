#include "sensing/beam_pattern.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "control/parameter_checks.h"

namespace hoverguard {

void BeamPattern::Validate(const std::string& path) const {
  if (is_explicit()) {
    for (std::size_t i = 0; i < directions_S.size(); ++i) {
      const double norm = directions_S[i].norm();
      if (!directions_S[i].allFinite() || !(norm > 1e-12)) {
        throw std::invalid_argument(path + ".directions_S[" + std::to_string(i) +
                                    "]: must be finite and non-zero (norm = " + FormatValue(norm) +
                                    ")");
      }
    }
    return;
  }
  if (elevations_deg.empty()) {
    throw std::invalid_argument(path + ".elevations_deg: must not be empty (or set directions_S)");
  }
  for (std::size_t i = 0; i < elevations_deg.size(); ++i) {
    RequireInRange(path + ".elevations_deg[" + std::to_string(i) + "]", elevations_deg[i], -90.0,
                   90.0);
  }
  if (columns < 1) {
    throw std::invalid_argument(path + ".columns = " + std::to_string(columns) + ": must be >= 1");
  }
}

int BeamPattern::beams() const {
  return static_cast<int>(is_explicit() ? directions_S.size() : elevations_deg.size());
}

int BeamPattern::column_count() const { return is_explicit() ? 1 : columns; }

std::size_t BeamPattern::ray_count() const {
  return static_cast<std::size_t>(beams()) * static_cast<std::size_t>(column_count());
}

std::vector<Eigen::Vector3f> BeamPattern::Directions() const {
  Validate("pattern");
  std::vector<Eigen::Vector3f> out;
  out.reserve(ray_count());
  if (is_explicit()) {
    for (const Eigen::Vector3d& d : directions_S) out.push_back(d.normalized().cast<float>());
    return out;
  }
  for (int c = 0; c < columns; ++c) {
    const double az = 2.0 * M_PI * c / columns;
    for (double el_deg : elevations_deg) {
      const double el = el_deg * M_PI / 180.0;
      // Computed in double and rounded once: |d| = 1 to float precision.
      out.emplace_back(static_cast<float>(std::cos(el) * std::cos(az)),
                       static_cast<float>(std::cos(el) * std::sin(az)),
                       static_cast<float>(-std::sin(el)));
    }
  }
  return out;
}

BeamPattern UniformSpinningPattern(int beams, double min_deg, double max_deg, int columns) {
  if (beams < 1) {
    throw std::invalid_argument("pattern.beams = " + std::to_string(beams) + ": must be >= 1");
  }
  if (beams > 1) RequireLess("pattern.min_deg", min_deg, "pattern.max_deg", max_deg);
  BeamPattern p;
  p.columns = columns;
  for (int b = 0; b < beams; ++b) {
    p.elevations_deg.push_back(beams == 1 ? min_deg
                                          : min_deg + (max_deg - min_deg) * b / (beams - 1));
  }
  p.Validate("pattern");
  return p;
}

BeamPattern Spinning16Pattern() { return UniformSpinningPattern(16, -15.0, 15.0, 1800); }

BeamPattern Spinning64Pattern(int columns) {
  return UniformSpinningPattern(64, -16.6, 16.6, columns);
}

BeamPattern ExplicitPattern(std::vector<Eigen::Vector3d> directions_S) {
  BeamPattern p;
  p.directions_S = std::move(directions_S);
  p.Validate("pattern");
  return p;
}

}  // namespace hoverguard
