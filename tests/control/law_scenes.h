#pragma once
// Canonical scenes for avoidance-law behaviour tests (issue: the laws people compare against),
// and a kinematic flight through them that needs nothing but control/:
//   wall head-on, wall at 45 deg, inside corner, 3 m corridor, two trunks, no data.
// Obstacles are infinite vertical walls (half-spaces) and infinite vertical cylinders, so exact
// distances and exact ray hits are one line each. Perception is ideal: every update (at
// perception_period) delivers the true tangent plane of every obstacle within sensing_range
// (a wall's plane, a trunk's tangent plane at its nearest point) and, when asked, the returns of
// a 16 x 1800 lidar (elevation -15..+15 deg) at the vehicle, within [min_range, max_range].
// The vehicle is a point whose acceleration tracks the reference:
//   x_ddot = x_ddot_r + (x_dot_r - x_dot) / tau,  |x_ddot| <= a_max,
// integrated with explicit Euler at the control interval (a law's behaviour, not the airframe's:
// the closed-loop tests fly the real vehicle).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/avoidance_law.h"

namespace hoverguard::law_scenes {

struct Wall {  // the half-space <p, n> < c is solid; n horizontal, toward free space
  Eigen::Vector3d n_I;
  double c;
};
struct Trunk {  // vertical cylinder
  Eigen::Vector2d centre;  // (north, east)
  double radius;
};

struct Scene {
  std::string name;
  std::vector<Wall> walls;
  std::vector<Trunk> trunks;

  // Distance from p to the nearest obstacle surface (+inf with none); < 0 inside a wall or trunk.
  double Distance(const Eigen::Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Wall& w : walls) d = std::min(d, p.dot(w.n_I) - w.c);
    for (const Trunk& t : trunks) d = std::min(d, (p.head<2>() - t.centre).norm() - t.radius);
    return d;
  }

  // The true tangent planes within `range` of p (ids: walls 0.., trunks 100..).
  std::vector<Plane> PlanesNear(const Eigen::Vector3d& p, double range) const {
    std::vector<Plane> planes;
    for (std::size_t i = 0; i < walls.size(); ++i) {
      if (p.dot(walls[i].n_I) - walls[i].c <= range) {
        planes.push_back({static_cast<int>(i), walls[i].n_I, walls[i].c});
      }
    }
    for (std::size_t i = 0; i < trunks.size(); ++i) {
      const Eigen::Vector2d r = p.head<2>() - trunks[i].centre;
      if (r.norm() - trunks[i].radius > range || r.norm() == 0.0) continue;
      const Eigen::Vector3d n(r.x() / r.norm(), r.y() / r.norm(), 0.0);
      const Eigen::Vector3d q(trunks[i].centre.x() + trunks[i].radius * n.x(),
                              trunks[i].centre.y() + trunks[i].radius * n.y(), p.z());
      planes.push_back({100 + static_cast<int>(i), n, q.dot(n)});
    }
    return planes;
  }

  // First hit along the unit ray o + s u, s in [0, max_range]; +inf when none.
  double Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double max_range) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Wall& w : walls) {
      const double rate = u.dot(w.n_I);  // the ray enters the solid when it moves against n
      if (rate < 0.0) {
        const double s = (o.dot(w.n_I) - w.c) / -rate;
        if (s >= 0.0) best = std::min(best, s);
      }
    }
    for (const Trunk& t : trunks) {
      const Eigen::Vector2d u2 = u.head<2>(), f = o.head<2>() - t.centre;
      const double a = u2.squaredNorm();
      if (a == 0.0) continue;
      const double b = f.dot(u2), disc = b * b - a * (f.squaredNorm() - t.radius * t.radius);
      if (disc < 0.0) continue;
      const double s = (-b - std::sqrt(disc)) / a;
      if (s >= 0.0) best = std::min(best, s);
    }
    return best <= max_range ? best : std::numeric_limits<double>::infinity();
  }

  // A 16 x 1800 scan's returns at o (elevations -15..+15 deg, world-aligned, yaw 0).
  RangeReturns Scan(const Eigen::Vector3d& o, double min_range, double max_range,
                    int beams = 16, int columns = 1800) const {
    RangeReturns r;
    r.valid = true;
    r.origin_I = o;
    r.min_range = min_range;
    r.max_range = max_range;
    r.min_elevation_rad = -15.0 * M_PI / 180.0;
    r.max_elevation_rad = 15.0 * M_PI / 180.0;
    for (int c = 0; c < columns; ++c) {
      const double az = 2.0 * M_PI * c / columns;
      for (int b = 0; b < beams; ++b) {
        const double el = r.min_elevation_rad +
                          (r.max_elevation_rad - r.min_elevation_rad) * b / std::max(1, beams - 1);
        // NED: elevation above the horizon points to -z.
        const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                -std::sin(el));
        const double s = Cast(o, u, max_range);
        if (std::isfinite(s) && s >= min_range) r.points_L.push_back((s * u).cast<float>());
      }
    }
    return r;
  }
};

// The canonical scenes; the vehicle starts at the origin, 2 m up (z = -2), flying north (+x).
inline Scene WallHeadOn() { return {"wall head-on", {{-Eigen::Vector3d::UnitX(), -10.0}}, {}}; }
inline Scene WallAt45() {  // wall through (10, 0), normal (-1, -1)/sqrt 2: approached at 45 deg
  const Eigen::Vector3d n = Eigen::Vector3d(-1.0, -1.0, 0.0).normalized();
  return {"wall at 45 deg", {{n, n.dot(Eigen::Vector3d(10.0, 0.0, 0.0))}}, {}};
}
inline Scene InsideCorner() {  // walls x = 10 and y = 10; flown into along (1, 1)
  return {"inside corner",
          {{-Eigen::Vector3d::UnitX(), -10.0}, {-Eigen::Vector3d::UnitY(), -10.0}},
          {}};
}
inline Scene Corridor3m() {  // walls y = +-1.5 along x
  return {"3 m corridor", {{-Eigen::Vector3d::UnitY(), -1.5}, {Eigen::Vector3d::UnitY(), -1.5}}, {}};
}
inline Scene TwoTrunks() {  // 0.3 m trunks at (10, +-0.9): a 1.2 m gap on the path
  return {"two trunks", {}, {{{10.0, 0.9}, 0.3}, {{10.0, -0.9}, 0.3}}};
}
inline Scene NoData() { return {"no data", {}, {}}; }

struct FlightOptions {
  double duration = 12.0;           // [s]
  double tau = 0.3;                 // [s] velocity tracking time constant
  double a_max = 8.0;               // [m/s^2]
  bool returns = false;             // deliver the scan's returns
  double min_range = 0.5, max_range = 40.0;
  int beams = 16, columns = 1800;
};

struct Flight {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p, v;
  std::vector<LawOutput> outputs;
  double min_distance = std::numeric_limits<double>::infinity();  // to the scene's surfaces
  Eigen::Vector3d p_end = Eigen::Vector3d::Zero();
};

// Flies `law` from p0 (at rest) with the stick stick(t, p) (world frame) through `scene`.
inline Flight Fly(const AvoidanceLaw& law, const LawPlatform& platform, const Scene& scene,
                  const std::function<Eigen::Vector3d(double, const Eigen::Vector3d&)>& stick,
                  const FlightOptions& options = {},
                  const Eigen::Vector3d& p0 = Eigen::Vector3d(0.0, 0.0, -2.0)) {
  Flight flight;
  LawVehicleState vehicle;
  vehicle.p_I = p0;
  std::unique_ptr<AvoidanceLawState> state = law.Initial(vehicle);
  const double dt = platform.dt_control;
  const long steps = std::lround(options.duration / dt);
  const long perceive_every = std::max(1L, std::lround(platform.perception_period / dt));
  for (long k = 0; k <= steps; ++k) {
    vehicle.t = k * dt;
    if (k % perceive_every == 0) {
      PerceivedObstacles obstacles;
      obstacles.time = vehicle.t;
      obstacles.planes = scene.PlanesNear(vehicle.p_I, platform.sensing_range);
      if (options.returns) {
        obstacles.returns = scene.Scan(vehicle.p_I, options.min_range, options.max_range,
                                       options.beams, options.columns);
      }
      law.Deliver(*state, obstacles, vehicle);
    }
    const Eigen::Vector3d s = stick(vehicle.t, vehicle.p_I);
    const LawOutput out = law.Evaluate(*state, s, vehicle);
    flight.t.push_back(vehicle.t);
    flight.p.push_back(vehicle.p_I);
    flight.v.push_back(vehicle.xdot_I);
    flight.outputs.push_back(out);
    flight.min_distance = std::min(flight.min_distance, scene.Distance(vehicle.p_I));
    if (k == steps) break;
    law.Step(*state, s, vehicle, out, dt);
    Eigen::Vector3d a = out.reference.xddot + (out.reference.xdot - vehicle.xdot_I) / options.tau;
    if (a.norm() > options.a_max) a *= options.a_max / a.norm();
    vehicle.p_I += dt * vehicle.xdot_I;
    vehicle.xdot_I += dt * a;
    vehicle.xddot_I = a;
  }
  flight.p_end = vehicle.p_I;
  return flight;
}

// A constant stick.
inline std::function<Eigen::Vector3d(double, const Eigen::Vector3d&)> Constant(
    const Eigen::Vector3d& v) {
  return [v](double, const Eigen::Vector3d&) { return v; };
}

}  // namespace hoverguard::law_scenes
