// hoverguard's control library in a loop of one's own: a pilot pushes the stick at 2 m/s toward
// a wall 8 m ahead; the paper's law, x_dot_r = x_dot_xi + sigma n (eq. (10)), with controller (8)
// on a vehicle model written here (not hoverguard's): translational dynamics
// m x_ddot = -T R e3 + m g e3 (NED), attitude following the commanded body rates exactly.
// Exit 0 when the vehicle stops short of the wall, 1 when it does not.
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/Geometry>

#include "control/chi_function.h"
#include "control/multi_plane_avoidance.h"
#include "control/reference_filter.h"
#include "control/velocity_controller.h"

using namespace hoverguard;

int main() {
  const double m = 2.5, g = 9.81, dt = 1e-3;
  const Plane wall{0, -Eigen::Vector3d::UnitX(), -8.0};  // x = 8, normal toward the vehicle
  const VelocityController controller(VelocityControllerParams{});  // Section V's gains
  const ReferenceFilter prefilter(ReferenceFilterParams{});
  const MultiPlaneAvoidance avoidance(SigmaFilterParams{},
                                      std::make_shared<PiecewiseChi>(PiecewiseChi::Params{24.0, 2.5}));

  Eigen::Vector3d p(0.0, 0.0, -2.0), v = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  VelocityControllerState controller_state;
  ReferenceFilterState stick_state;
  MultiPlaneAvoidanceState sigma_state = avoidance.UpdatePlanes({}, {wall}, p);
  const Eigen::Vector3d stick(2.0, 0.0, 0.0);
  const Eigen::Vector3d F_e(0.0, 0.0, m * g);  // gravity, known exactly
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double min_distance = wall.Distance(p);

  for (int k = 0; k < 20000; ++k) {  // 20 s
    const MultiPlaneAvoidanceOutput avoid =
        avoidance.Evaluate(sigma_state, ReferenceFilter::Output(stick_state), p, v, a);
    VelocityControllerInput in;
    in.q_IB = q;
    in.xdot_I = v;
    in.F_e_I = F_e;
    in.reference = avoid.reference;
    const VelocityControllerOutput command = controller.Compute(controller_state, in);

    // The vehicle: thrust along -b3, body rates as commanded.
    a = (-command.thrust * (q * Eigen::Vector3d::UnitZ()) + F_e) / m;
    sigma_state = avoidance.Step(sigma_state, p, v, a, dt);
    controller_state = VelocityController::Step(controller_state, command, dt);
    stick_state = prefilter.Step(stick_state, stick, dt);
    p += dt * v + 0.5 * dt * dt * a;
    v += dt * a;
    const Eigen::Vector3d w = command.omega_d_B * dt;
    if (w.norm() > 0) q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
    min_distance = std::min(min_distance, wall.Distance(p));
  }
  std::printf("closest approach to the wall: %.3f m; final speed %.4f m/s\n", min_distance,
              v.norm());
  return min_distance > 0.5 && v.norm() < 0.05 ? 0 : 1;
}
