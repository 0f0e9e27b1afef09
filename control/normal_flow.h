#pragma once
// Lemma 2's input measured by an optical-flow sensor (Section IV): per plane the law tracks, the
// normal optical flow phi_perp := -<phi, n0> = -d_dot/d, phi the translational flow x_dot/d of
// the surface seen along -n0. What a vehicle's flow sensor would hand its flight code (Eigen-free).
// A law that reads it (AvoidanceLaw::needs().normal_flow) names the planes it wants the flow of
// (FlowPlanes) and is given the readings (DeliverFlow); docs/ARCHITECTURE.md, "one loop, three
// seams".

#include <vector>

namespace hoverguard {

struct NormalFlowReading {
  int plane_id = -1;      // the plane (control/plane.h) it was measured for
  bool valid = false;     // false: nothing textured in view along -n0 within the sensor's range
  double phi_perp = 0.0;  // [1/s] -<phi, n0>; 0 when not valid
};

struct NormalFlowUpdate {
  double time = 0.0;  // [s] when it was measured
  std::vector<NormalFlowReading> readings;  // one per plane asked for, in the order asked
};

}  // namespace hoverguard
