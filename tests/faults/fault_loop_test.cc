// Each injected fault (src/faults/fault_config.h) flown in the closed loop, showing what it does:
// a blackout takes and delivers no update in its interval (the law keeps the planes it had), a
// frozen fault delivers identical planes and returns, dropout bursts and spurious returns edit
// the scans (lidar and the oracle's returns), a latency spike delays deliveries by exactly its
// latency, a gust makes the true external force the one of the gusted wind, a thrust loss caps
// the thrust at (1 - x) T_max. And a faulty run's LoopState still clones bit for bit.
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "src/faults/fault_perception.h"
#include "src/loop/closed_loop.h"
#include "src/mission/collision_monitor.h"
#include "src/mission/law_registry.h"
#include "src/mission/lidar_sensing.h"
#include "src/mission/mission_judge.h"
#include "src/mission/oracle_sensing.h"
#include "src/mission/pilot_stick.h"
#include "src/vehicle/external_force.h"
#include "src/world/generators.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool Same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z());
}

// A 1 m thick wall whose face is the plane x = 0, 60 m wide and high.
WorldModel Wall() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  world.objects[0].id = 0;
  world.source = "test wall";
  return world;
}

// A careless pilot 8 m in front of the wall, pushing toward it at 2 m/s.
MissionConfig TowardTheWall() {
  MissionConfig mission;
  mission.world_file = "test wall";
  mission.perception.mode = PerceptionMode::kOracle;
  mission.start.p_I = Eigen::Vector3d(-8.0, 0.0, -2.0);
  mission.goal.enabled = false;
  mission.pilot.kind = PilotKind::kCareless;
  mission.pilot.speed = 2.0;
  mission.pilot.goal_I = Eigen::Vector3d(10.0, 0.0, -2.0);
  mission.duration = 6.0;
  return mission;
}

// A law that delegates to another and records when each update reaches it.
struct DeliveryLog {
  std::vector<double> taken, delivered;  // [s] PerceivedObstacles::time, the tick's t
  std::vector<std::size_t> returns;      // returns.points_L.size() (0 when invalid)
};
class RecordingLaw : public AvoidanceLaw {
 public:
  RecordingLaw(std::unique_ptr<AvoidanceLaw> inner, DeliveryLog* log)
      : inner_(std::move(inner)), log_(log) {}
  std::string name() const override { return inner_->name(); }
  LawNeeds needs() const override { return inner_->needs(); }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& v) const override {
    return inner_->Initial(v);
  }
  void Deliver(AvoidanceLawState& s, const PerceivedObstacles& o,
               const LawVehicleState& v) const override {
    log_->taken.push_back(o.time);
    log_->delivered.push_back(v.t);
    log_->returns.push_back(o.returns.valid ? o.returns.points_L.size() : 0);
    inner_->Deliver(s, o, v);
  }
  LawOutput Evaluate(const AvoidanceLawState& s, const Eigen::Vector3d& stick,
                     const LawVehicleState& v) const override {
    return inner_->Evaluate(s, stick, v);
  }
  void Step(AvoidanceLawState& s, const Eigen::Vector3d& stick, const LawVehicleState& v,
            const LawOutput& out, double dt) const override {
    inner_->Step(s, stick, v, out, dt);
  }

 private:
  std::unique_ptr<AvoidanceLaw> inner_;
  DeliveryLog* log_;
};

// Records what the observers see.
struct Recorder : RunObserver {
  struct Perceived {
    double t;
    std::vector<Plane> planes;
    RangeReturns returns;
    std::size_t scan_returns;  // LidarScan::return_count (0 without a scan)
    std::vector<Eigen::Vector3f> scan_points_L;
  };
  std::vector<Perceived> perceived;
  struct Tick {
    double t;
    int planes;
    double thrust, command;
    Eigen::Vector3d F_e, xdot;
    Eigen::Quaterniond q;
  };
  std::vector<Tick> ticks;
  void OnPerception(const PerceptionEvent& e) override {
    Perceived p{e.t, e.update.planes, e.update.returns, e.scan ? e.scan->return_count : 0, {}};
    if (e.scan) {
      for (std::size_t i = 0; i < e.scan->size(); ++i) {
        if (HasReturn(e.scan->status[i])) p.scan_points_L.push_back(e.scan->points_L[i]);
      }
    }
    perceived.push_back(std::move(p));
  }
  void OnControl(const ControlTick& c) override {
    ticks.push_back({c.t, c.law_output.planes, c.applied.thrust, c.command.thrust,
                     c.controller_input.F_e_I, c.vehicle.xdot_I, c.body.q_IB});
  }
};

// The mission's seams around the faults, as RunMission wires them.
struct FaultLoop {
  FaultLoop(const MissionConfig& m, bool lidar = false)
      : mission(m),
        world(Wall()),
        truth(world),
        monitor(truth, mission.validation, mission.stack.vehicle, mission.stack.wind_I),
        judge(mission, world, monitor),
        pilot(mission.pilot) {
    mission.Validate();
    std::unique_ptr<AvoidanceLaw> inner = MakeMissionLaw(mission);
    const bool returns = inner->needs().returns;
    law = std::make_unique<RecordingLaw>(std::move(inner), &log);
    EmbreeSceneConfig scene_config;
    scene_config.threads = 1;
    if (lidar || returns) scene = std::make_unique<EmbreeScene>(world, scene_config);
    if (lidar) {
      base =
          std::make_unique<LidarSensing>(*scene, mission.perception, mission.avoidance.chi.d_star,
                                         DeriveSeed(mission.seed, 1), returns);
    } else {
      base = std::make_unique<OracleSensing>(
          world, mission.avoidance.chi.d_star + mission.perception.planes.range_margin,
          mission.perception.oracle, scene.get(), mission.perception.lidar);
    }
    faulty = std::make_unique<FaultyPerception>(*base, mission.faults, mission.duration,
                                                DeriveSeed(mission.seed, 5));
    config.steps = std::lround(mission.duration / mission.stack.dt);
    config.perception_every = 100;  // 10 Hz at 1 kHz
    config.log_every = 20;
    config.latency = mission.perception.latency;
    config.time_stages = false;
    config.vehicle_faults = VehicleFaultsOf(mission.faults);
    loop = std::make_unique<ClosedLoop>(mission.stack, config, pilot, *faulty, *law, judge);
  }
  LoopState Initial() const {
    RigidBodyState start;
    start.p_I = mission.start.p_I;
    return loop->Initial(start, DeriveSeed(mission.seed, 2));
  }
  LoopState Fly(Recorder* recorder) const {
    LoopState s = Initial();
    std::vector<RunObserver*> observers;
    if (recorder) observers.push_back(recorder);
    loop->Run(s, observers);
    return s;
  }
  MissionConfig mission;
  WorldModel world;
  GroundTruth truth;
  CollisionMonitor monitor;
  MissionJudge judge;
  PilotStick pilot;
  DeliveryLog log;
  std::unique_ptr<AvoidanceLaw> law;
  std::unique_ptr<EmbreeScene> scene;
  std::unique_ptr<Perception> base;
  std::unique_ptr<FaultyPerception> faulty;
  LoopConfig config;
  std::unique_ptr<ClosedLoop> loop;
};

FaultConfig Fault(FaultKind kind, double start_s, double duration_s) {
  FaultConfig f;
  f.kind = kind;
  f.start_s = start_s;
  f.duration_s = duration_s;
  return f;
}

bool In(double t, double a, double b) { return FaultIntervalContains(a, b - a, t); }

TEST(Blackout, NoUpdateIsTakenOrDeliveredAndTheLawKeepsItsPlanes) {
  MissionConfig m = TowardTheWall();
  m.faults = {Fault(FaultKind::kBlackout, 2.0, 1.5)};
  const FaultLoop f(m);
  Recorder r;
  const LoopState s = f.Fly(&r);
  // 10 Hz over [2, 3.5): exactly 15 updates dropped, none seen, none delivered.
  const FaultActivity& a = FaultyPerception::Activity(*s.perception)[0];
  EXPECT_EQ(a.updates_dropped, 15);
  EXPECT_EQ(s.statistics.perception_updates, 61 - 15);  // t = 0, 0.1, ..., 6.0
  for (const Recorder::Perceived& p : r.perceived) EXPECT_FALSE(In(p.t, 2.0, 3.5)) << p.t;
  for (double t : f.log.delivered) EXPECT_FALSE(In(t, 2.0, 3.5)) << t;
  ASSERT_EQ(f.log.taken.size(), 46u);
  // The wall is in range: the law flies on the planes of the update at 1.9 s through the blackout.
  int planes_at_start = -1;
  for (const Recorder::Tick& t : r.ticks) {
    if (std::abs(t.t - 1.998) < 1e-9) planes_at_start = t.planes;
    if (In(t.t, 2.0, 3.5)) {
      EXPECT_EQ(t.planes, planes_at_start) << t.t;
    }
  }
  EXPECT_GT(planes_at_start, 0);
}

TEST(Frozen, RepeatsTheFirstUpdateOfItsIntervalIdentically) {
  MissionConfig m = TowardTheWall();
  m.avoidance.law = "px4_cp";  // reads the returns: the oracle casts a noise-free scan
  m.faults = {Fault(FaultKind::kFrozen, 1.0, 1.0)};
  const FaultLoop f(m);
  Recorder r;
  const LoopState s = f.Fly(&r);
  EXPECT_EQ(FaultyPerception::Activity(*s.perception)[0].updates_repeated, 9);
  const Recorder::Perceived* first = nullptr;
  int repeated = 0;
  for (const Recorder::Perceived& p : r.perceived) {
    if (!In(p.t, 1.0, 2.0)) continue;
    if (!first) {
      first = &p;
      continue;
    }
    ++repeated;
    ASSERT_TRUE(p.returns.valid);
    EXPECT_TRUE(Same(p.returns.origin_I, first->returns.origin_I));
    ASSERT_EQ(p.returns.points_L.size(), first->returns.points_L.size());
    EXPECT_TRUE(p.returns.points_L == first->returns.points_L);
    ASSERT_EQ(p.planes.size(), first->planes.size());
    for (std::size_t i = 0; i < p.planes.size(); ++i) {
      EXPECT_TRUE(Same(p.planes[i].n_I, first->planes[i].n_I));
      EXPECT_TRUE(Same(p.planes[i].c, first->planes[i].c));
    }
  }
  EXPECT_EQ(repeated, 9);
  ASSERT_NE(first, nullptr);
  EXPECT_GT(first->returns.points_L.size(), 100u);
  // After the interval the scans are taken again, from where the vehicle has moved.
  for (const Recorder::Perceived& p : r.perceived) {
    if (std::abs(p.t - 2.0) < 1e-9) {
      EXPECT_FALSE(Same(p.returns.origin_I, first->returns.origin_I));
    }
  }
}

TEST(DropoutBurst, LosesEveryReturnDuringItsBurstsInTheLidarChain) {
  MissionConfig m = TowardTheWall();
  m.perception.mode = PerceptionMode::kLidar;
  FaultConfig burst = Fault(FaultKind::kDropoutBurst, 1.0, 4.0);
  burst.rate_hz = 2.0;
  burst.burst_s = 0.35;
  burst.probability = 1.0;
  m.faults = {burst};
  const FaultLoop f(m, /*lidar=*/true);
  Recorder r;
  const LoopState s = f.Fly(&r);
  const std::vector<TimeWindow> windows = f.faulty->Windows(0, m.duration);
  ASSERT_GE(windows.size(), 3u);  // ~8 expected
  long in_burst = 0, dropped_seen = 0;
  for (const Recorder::Perceived& p : r.perceived) {
    bool burst_on = false;
    for (const TimeWindow& w : windows) burst_on = burst_on || In(p.t, w.first, w.second);
    if (burst_on) {
      ++in_burst;
      EXPECT_EQ(p.scan_returns, 0u) << p.t;
    } else {
      EXPECT_GT(p.scan_returns, 1000u) << p.t;  // the wall and the ground
    }
  }
  const FaultActivity& a = FaultyPerception::Activity(*s.perception)[0];
  EXPECT_GT(in_burst, 0);
  EXPECT_EQ(a.scans_affected, in_burst);
  EXPECT_GT(a.returns_dropped, 1000 * in_burst);
  (void)dropped_seen;
  // The windows are a Poisson process's: from the fault's seed, within [1, 5).
  for (const TimeWindow& w : windows) {
    EXPECT_GE(w.first, 1.0);
    EXPECT_LE(w.second, 5.0);
    EXPECT_LE(w.second - w.first, 0.35 + 1e-12);
  }
  EXPECT_EQ(windows, DrawBurstWindows(burst, m.duration, DeriveSeed(DeriveSeed(m.seed, 5), 0)));
}

TEST(DropoutBurst, AppliesToTheOraclesReturnsWithItsProbability) {
  MissionConfig m = TowardTheWall();
  m.avoidance.law = "px4_cp";
  FaultConfig burst = Fault(FaultKind::kDropoutBurst, 0.0, 6.0);
  burst.rate_hz = 100.0;
  burst.burst_s = 6.0;  // from its first onset (a few ms in) to the end
  burst.probability = 0.5;
  m.faults = {burst};
  const FaultLoop f(m);
  ASSERT_FALSE(f.faulty->Windows(0, 6.0).empty());
  ASSERT_LT(f.faulty->Windows(0, 6.0)[0].first, 0.1);
  // Up to the update at t = 0.1 s: the one at t = 0 is clean, so both runs take it from the
  // same pose, the noise-free scan along the same rays.
  Recorder r;
  LoopState s = f.Initial();
  f.loop->Run(s, {&r}, 101);
  MissionConfig clean = m;
  clean.faults.clear();
  const FaultLoop g(clean);
  Recorder q;
  LoopState c = g.Initial();
  g.loop->Run(c, {&q}, 101);
  ASSERT_EQ(r.perceived.size(), 2u);
  ASSERT_EQ(q.perceived.size(), 2u);
  EXPECT_TRUE(Same(r.perceived[1].returns.origin_I, q.perceived[1].returns.origin_I));
  const std::size_t all = q.perceived[1].returns.points_L.size();
  const std::size_t kept = r.perceived[1].returns.points_L.size();
  const FaultActivity& a = FaultyPerception::Activity(*s.perception)[0];
  EXPECT_EQ(a.scans_affected, 1);
  EXPECT_EQ(static_cast<long>(kept) + a.returns_dropped, static_cast<long>(all));
  EXPECT_NEAR(static_cast<double>(kept) / static_cast<double>(all), 0.5,
              0.02);  // thousands of rays
  EXPECT_EQ(r.perceived[0].returns.points_L, q.perceived[0].returns.points_L);
}

TEST(Spurious, EveryRayReturnsFromNothingWithinItsRange) {
  MissionConfig m = TowardTheWall();
  m.avoidance.law = "px4_cp";
  FaultConfig spurious = Fault(FaultKind::kSpurious, 1.0, 0.5);
  spurious.probability = 1.0;
  spurious.max_range_m = 3.0;
  m.faults = {spurious};
  const FaultLoop f(m);
  Recorder r;
  const LoopState s = f.Fly(&r);
  long injected = 0;
  int scans = 0;
  for (const Recorder::Perceived& p : r.perceived) {
    ASSERT_TRUE(p.returns.valid);
    if (In(p.t, 1.0, 1.5)) {
      ++scans;
      injected += static_cast<long>(p.returns.points_L.size());
      for (const Eigen::Vector3f& x : p.returns.points_L) {
        EXPECT_GE(x.norm(), 0.5 - 1e-5);
        EXPECT_LE(x.norm(), 3.0 + 1e-5);
      }
    } else {
      for (const Eigen::Vector3f& x : p.returns.points_L) {  // on the wall's face x = 0
        EXPECT_NEAR(p.returns.origin_I.x() + x.x(), 0.0, 1e-4) << p.t;
      }
    }
  }
  EXPECT_EQ(scans, 5);
  const FaultActivity& a = FaultyPerception::Activity(*s.perception)[0];
  EXPECT_EQ(a.scans_affected, 5);
  EXPECT_EQ(a.returns_injected, injected);  // p = 1: every returned point is spurious
  EXPECT_EQ(injected, 5 * 16 * 1800);       // every ray of the 16 x 1800 lidar
}

TEST(LatencySpike, DelaysEachUpdateOfItsIntervalByItsLatency) {
  MissionConfig m = TowardTheWall();
  m.perception.latency = 0.04;
  FaultConfig spike = Fault(FaultKind::kLatencySpike, 2.0, 1.0);
  spike.latency_s = 0.3;
  m.faults = {spike};
  const FaultLoop f(m);
  const LoopState s = f.Fly(nullptr);
  EXPECT_EQ(FaultyPerception::Activity(*s.perception)[0].updates_delayed, 10);
  ASSERT_EQ(f.log.taken.size(), f.log.delivered.size());
  for (std::size_t i = 0; i < f.log.taken.size(); ++i) {
    const double taken = f.log.taken[i], lag = f.log.delivered[i] - taken;
    if (In(taken, 2.0, 3.0)) {
      EXPECT_NEAR(lag, 0.34, 1e-9) << taken;  // 0.04 + 0.3, on a control tick (2 ms)
    } else if (taken < 2.0 || taken >= 3.3) {
      EXPECT_NEAR(lag, 0.04, 1e-9) << taken;
    } else {
      // Taken in [3.0, 3.3): in order behind the last delayed one (delivered at 3.24 s).
      EXPECT_NEAR(f.log.delivered[i], std::max(taken + 0.04, 3.24), 1e-9) << taken;
    }
  }
}

TEST(Gust, TheExternalForceIsTheGustedWindsInItsInterval) {
  MissionConfig m = TowardTheWall();
  m.stack.use_true_external_force = true;  // the controller is given F_e: it shows the wind
  m.stack.wind_I = Eigen::Vector3d(0.5, 0.0, 0.0);
  FaultConfig gust = Fault(FaultKind::kGust, 1.0, 1.5);
  gust.wind_mps = Eigen::Vector3d(0.0, 6.0, -1.0);
  m.faults = {gust};
  const FaultLoop f(m);
  Recorder r;
  const LoopState s = f.Fly(&r);
  int gusted = 0;
  for (const Recorder::Tick& t : r.ticks) {
    const bool on = In(t.t, 1.0, 2.5);
    gusted += on;
    const Eigen::Vector3d wind = m.stack.wind_I + (on ? gust.wind_mps : Eigen::Vector3d::Zero());
    EXPECT_TRUE(Same(t.F_e, ExternalForce(m.stack.vehicle, t.q, t.xdot, wind))) << t.t;
  }
  EXPECT_EQ(gusted, 750);  // 1.5 s at 500 Hz
  EXPECT_EQ(s.statistics.gust_steps[0], 1500);
  // The gust changed the force (the controller, given it, holds the vehicle on course); with
  // the F_e observer instead, the vehicle is pushed east until the observer catches up.
  for (const Recorder::Tick& t : r.ticks) {
    if (std::abs(t.t - 2.0) < 1e-9) {
      EXPECT_GT((t.F_e - ExternalForce(m.stack.vehicle, t.q, t.xdot, m.stack.wind_I)).norm(), 1.0);
    }
  }
  MissionConfig observed = m;
  observed.stack.use_true_external_force = false;
  MissionConfig calm = observed;
  calm.faults.clear();
  const LoopState pushed = FaultLoop(observed).Fly(nullptr), still = FaultLoop(calm).Fly(nullptr);
  EXPECT_GT(pushed.body.p_I.y() - still.body.p_I.y(), 0.005);  // measured 7.7 mm
}

TEST(Gust, OneMinusCosineRisesToItsPeakAtMidInterval) {
  WindGust g{2.0, 1.0, Eigen::Vector3d(0.0, 4.0, 0.0), GustShape::kOneMinusCosine};
  EXPECT_TRUE(g.At(1.999).isZero());
  EXPECT_NEAR(g.At(2.0).y(), 0.0, 1e-12);
  EXPECT_NEAR(g.At(2.25).y(), 2.0, 1e-12);
  EXPECT_NEAR(g.At(2.5).y(), 4.0, 1e-12);
  EXPECT_TRUE(g.At(3.0).isZero());
  VehicleFaults faults;
  faults.gusts = {g, {2.4, 1.0, Eigen::Vector3d(1.0, 0.0, 0.0), GustShape::kStep}};
  EXPECT_TRUE(faults.Wind(Eigen::Vector3d(0, 0, 1), 2.5).isApprox(Eigen::Vector3d(1.0, 4.0, 1.0)));
  EXPECT_DOUBLE_EQ(faults.MaxGustSpeed(), 5.0);
}

TEST(ThrustLoss, CapsTheThrustAtTheLostShareOfTMax) {
  MissionConfig m = TowardTheWall();
  m.pilot.goal_I = Eigen::Vector3d(-8.0, 0.0, -40.0);  // straight up, as fast as allowed
  m.pilot.speed = 6.0;
  m.avoidance.clamp_stick_speed = false;
  FaultConfig loss = Fault(FaultKind::kThrustLoss, 0.5, 1.5);
  loss.loss_percent = 40.0;
  m.faults = {loss};
  const FaultLoop f(m);
  Recorder r;
  const LoopState s = f.Fly(&r);
  const double t_max = m.stack.vehicle.limits.thrust_max;
  double inside = 0.0, calm_inside = 0.0;
  long capped = 0;
  for (const Recorder::Tick& t : r.ticks) {
    EXPECT_LE(t.thrust, t_max);
    if (In(t.t, 0.5, 2.0)) {
      inside = std::max(inside, t.thrust);
      capped += t.command > 0.6 * t_max;
    }
  }
  EXPECT_EQ(inside, 0.6 * t_max);  // the clamp's bound, exactly
  EXPECT_GT(capped, 10);
  EXPECT_EQ(s.statistics.thrust_loss_capped_ticks[0], capped);
  // Without the loss the same climb uses more than (1 - x) T_max in that interval.
  MissionConfig full = m;
  full.faults.clear();
  Recorder q;
  FaultLoop(full).Fly(&q);
  for (const Recorder::Tick& t : q.ticks) {
    if (In(t.t, 0.5, 2.0)) calm_inside = std::max(calm_inside, t.thrust);
  }
  EXPECT_GT(calm_inside, 0.6 * t_max + 1.0);
}

TEST(Faults, AFaultyRunsSnapshotContinuesBitForBit) {
  MissionConfig m = TowardTheWall();
  m.avoidance.law = "px4_cp";
  FaultConfig spike = Fault(FaultKind::kLatencySpike, 1.0, 3.0);
  spike.probability = 0.5;  // draws from the faults' generator
  spike.latency_s = 0.15;
  FaultConfig spurious = Fault(FaultKind::kSpurious, 2.0, 2.0);
  spurious.probability = 0.01;
  FaultConfig gust = Fault(FaultKind::kGust, 2.5, 1.0);
  gust.wind_mps = Eigen::Vector3d(0.0, 3.0, 0.0);
  gust.shape = GustShape::kOneMinusCosine;
  FaultConfig loss = Fault(FaultKind::kThrustLoss, 2.0, 2.0);
  loss.loss_percent = 30.0;
  m.faults = {spike, Fault(FaultKind::kFrozen, 2.2, 0.5), spurious, gust, loss};
  const FaultLoop f(m);
  const LoopState whole = f.Fly(nullptr);
  LoopState first = f.Initial();
  f.loop->Run(first, {}, 2417);  // a frozen update held, the gust on
  LoopState restored = first.Clone();
  f.loop->Run(first, {});
  f.loop->Run(restored, {});
  for (const LoopState* s : {&first, &restored}) {
    EXPECT_TRUE(Same(s->body.p_I, whole.body.p_I));
    EXPECT_TRUE(Same(s->body.v_B, whole.body.v_B));
    const auto& a = FaultyPerception::Activity(*s->perception);
    const auto& b = FaultyPerception::Activity(*whole.perception);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].updates_delayed, b[i].updates_delayed);
      EXPECT_EQ(a[i].updates_repeated, b[i].updates_repeated);
      EXPECT_EQ(a[i].returns_injected, b[i].returns_injected);
    }
    EXPECT_EQ(s->statistics.thrust_loss_capped_ticks, whole.statistics.thrust_loss_capped_ticks);
    EXPECT_EQ(s->statistics.gust_steps, whole.statistics.gust_steps);
  }
  const auto& b = FaultyPerception::Activity(*whole.perception);
  EXPECT_GT(b[0].updates_delayed, 5);
  EXPECT_LT(b[0].updates_delayed, 25);
  EXPECT_GT(b[1].updates_repeated, 0);
  EXPECT_GT(b[2].returns_injected, 0);
}

}  // namespace
}  // namespace hoverguard
