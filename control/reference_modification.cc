#include "control/reference_modification.h"

namespace hoverguard {

VelocityReference ModifyReference(const VelocityReference& joystick,
                                  const std::vector<AvoidanceTerm>& terms) {
  VelocityReference reference = joystick;
  for (const AvoidanceTerm& term : terms) {  // eq. (10)
    reference.xdot += term.sigma.sigma * term.n_I;
    reference.xddot += term.sigma.sigma_dot * term.n_I;
    reference.x3 += term.sigma.sigma_ddot * term.n_I;
  }
  return reference;
}

}  // namespace hoverguard
