#include "src/report/run_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/output/figure_writer.h"

namespace hoverguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Andrew's monotone chain over (east, north) points; the hull closed (first point repeated).
std::vector<Eigen::Vector2d> Hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k);  // the last equals the first: closed
  return h;
}

void Point(PlotSeries* s, const Eigen::Vector3d& p_I) {
  s->x.push_back(p_I.y());  // east right
  s->y.push_back(p_I.x());  // north up
}

}  // namespace

void WriteRunFigures(const std::string& dir, const MissionConfig& mission,
                     const MissionResult& result, const WorldModel& world,
                     const ReplayRecording& recording) {
  Figure series;
  series.title = result.mission + " (" + result.law + ", " + result.perception + ", seed " +
                 std::to_string(result.seed) + ")";
  series.x_label = "t [s]";
  PlotSeries clearance{"clearance", {}, {}}, speed{"speed", {}, {}}, sum{"|sum sigma_i n_i|", {}, {}},
      largest{"largest sigma_i", {}, {}}, ground{"ground", {}, {}}, other{"other obstacles", {}, {}};
  for (const ReplayFrame& f : recording.frames) {
    clearance.x.push_back(f.t);
    clearance.y.push_back(f.clearance);
    ground.x.push_back(f.t);
    ground.y.push_back(f.ground_clearance);  // NaN (none within reach): not drawn
    other.x.push_back(f.t);
    other.y.push_back(f.obstacle_clearance);
    speed.x.push_back(f.t);
    speed.y.push_back(f.v_I.norm());
    sum.x.push_back(f.t);
    sum.y.push_back(f.sigma_sum);
    double s_max = 0.0;
    for (const auto& entry : f.sigma) s_max = std::max(s_max, entry.second);
    largest.x.push_back(f.t);
    largest.y.push_back(s_max);
  }
  series.panels = {{"clearance [m]", {clearance, ground, other}, {0.0}},
                   {"speed [m/s]", {speed}, {}},
                   {"sigma [m/s]", {sum, largest}, {}}};
  WriteFigurePng(series, dir + "/run_timeseries.png");

  // The map: the obstacles whose footprint comes within 10 m of the trajectory's box.
  Eigen::AlignedBox2d box;
  for (const ReplayFrame& f : recording.frames) box.extend(Eigen::Vector2d(f.p_I.y(), f.p_I.x()));
  if (mission.goal.enabled) box.extend(Eigen::Vector2d(mission.goal.p_I.y(), mission.goal.p_I.x()));
  if (box.isEmpty()) box.extend(Eigen::Vector2d(mission.start.p_I.y(), mission.start.p_I.x()));
  Eigen::AlignedBox2d near(box.min().array() - 10.0, box.max().array() + 10.0);
  PlotSeries path{"trajectory", {}, {}}, obstacles{"obstacles (footprints)", {}, {}};
  for (const ReplayFrame& f : recording.frames) Point(&path, f.p_I);
  for (const WorldObject& object : world.objects) {
    if (object.kind == ObjectKind::kGroundPlane || object.kind == ObjectKind::kHeightfield) continue;
    std::vector<Eigen::Vector2d> footprint;
    for (const Eigen::Vector3d& v : object.mesh.vertices_I) footprint.emplace_back(v.y(), v.x());
    const std::vector<Eigen::Vector2d> hull = Hull(footprint);
    Eigen::AlignedBox2d object_box;
    for (const Eigen::Vector2d& p : hull) object_box.extend(p);
    if (hull.empty() || !object_box.intersects(near)) continue;
    for (const Eigen::Vector2d& p : hull) {
      obstacles.x.push_back(p.x());
      obstacles.y.push_back(p.y());
    }
    obstacles.x.push_back(kNaN);  // a break between two footprints
    obstacles.y.push_back(kNaN);
  }
  PlotSeries start{"start", {}, {}}, goal{"goal", {}, {}},
      event{result.collided ? "collision" : "min clearance", {}, {}};
  Point(&start, mission.start.p_I);
  if (mission.goal.enabled) Point(&goal, mission.goal.p_I);
  if (result.collided) {
    Point(&event, result.collision.p_I);
  } else if (std::isfinite(result.min_clearance_m)) {
    Point(&event, result.min_clearance_p_I);
  }
  Figure map;
  map.title = series.title + ": top down";
  map.x_label = "east [m]";
  const Eigen::Vector2d extent = near.sizes();
  // Near equal scales: the plot area (the figure less ~150 px of margins) shaped like the extent.
  const double aspect = extent.y() / std::max(1.0, extent.x());  // north / east
  map.height_px = aspect >= 1.0 ? 1400 : std::clamp(static_cast<int>(150 + 1000 * aspect), 400, 1400);
  map.width_px = aspect >= 1.0 ? std::clamp(static_cast<int>(150 + 1250 / aspect), 500, 1400) : 1150;
  map.panels = {{"north [m]", {path, obstacles, start, goal, event}, {}}};
  WriteFigurePng(map, dir + "/run_map.png");
}

}  // namespace hoverguard
