// Exploration (temporary): flies the canonical scenes and prints what happens.
#include "control/ac_avoid_law.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {
using namespace law_scenes;

LawPlatform Platform() {
  LawPlatform p;
  p.sensing_range = 40.0;
  return p;
}

TEST(Explore, Scenes) {
  const LawPlatform platform = Platform();
  const std::unique_ptr<AvoidanceLaw> law = MakeAcAvoidLaw(platform, LawParameters("avoidance.ac_avoid", {}));
  FlightOptions o;
  o.returns = true;
  o.duration = 20.0;
  struct Case { Scene scene; Eigen::Vector3d stick; };
  const double r = 1.0 / std::sqrt(2.0);
  std::vector<Case> cases = {
      {WallHeadOn(), {1, 0, 0}}, {WallHeadOn(), {2, 0, 0}}, {WallAt45(), {2, 0, 0}},
      {InsideCorner(), {2 * r, 2 * r, 0}}, {Corridor3m(), {2, 0, 0}}, {TwoTrunks(), {2, 0, 0}},
      {TwoTrunks(), {1, 0, 0}}, {NoData(), {2, 0, 0}}};
  for (const Case& c : cases) {
    const Flight f = Fly(*law, platform, c.scene, Constant(c.stick), o);
    double vmax_after = 0;
    std::printf("%-16s stick %.2f: min_d %.4f end (%.3f %.3f %.3f) d_end %.4f v_end (%.3f %.3f %.3f) planes %d\n",
                c.scene.name.c_str(), c.stick.norm(), f.min_distance, f.p_end.x(), f.p_end.y(), f.p_end.z(),
                c.scene.Distance(f.p_end), f.v.back().x(), f.v.back().y(), f.v.back().z(), f.outputs.back().planes);
    for (double t : {2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0}) {
      const std::size_t k = static_cast<std::size_t>(t / platform.dt_control);
      if (k >= f.p.size()) continue;
      std::printf("   t %5.1f p (%.3f %.3f %.3f) d %.3f v (%.3f %.3f %.3f) lim (%.3f %.3f %.3f)\n", t, f.p[k].x(), f.p[k].y(), f.p[k].z(),
                  c.scene.Distance(f.p[k]), f.v[k].x(), f.v[k].y(), f.v[k].z(), f.outputs[k].limited_I.x(), f.outputs[k].limited_I.y(), f.outputs[k].limited_I.z());
    }
    (void)vmax_after;
  }
}

}  // namespace
}  // namespace hoverguard
