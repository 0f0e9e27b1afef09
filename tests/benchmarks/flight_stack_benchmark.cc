// Speed of the flight stack: one controller step, one dynamics step, and the paper's 100 s
// scenario (Simulation 1) at 1 kHz. The target: the scenario >= 1000x real time.
#include <memory>

#include <benchmark/benchmark.h>

#include "control/external_force_observer.h"
#include "control/inner_rate_loop.h"
#include "control/reference_modification.h"
#include "control/section_v_pilot.h"
#include "control/sigma_filter.h"
#include "control/velocity_controller.h"
#include "src/paper/paper_simulations.h"
#include "src/vehicle/rigid_body_dynamics.h"

namespace hoverguard {
namespace {

// Everything the outer loop does per tick: sigma filter, eq. (10), observer, eq. (8), Gamma.
void BM_ControllerStep(benchmark::State& state) {
  const VelocityController controller({});
  const InnerRateLoop inner_loop({});
  const ExternalForceObserver observer({});
  const SigmaFilter sigma_filter({}, std::make_shared<PiecewiseChi>(PiecewiseChi::Params{}));
  VelocityControllerState controller_state;
  ExternalForceObserverState observer_state;
  observer_state.F_hat = Eigen::Vector3d(0, 0, 2.5 * 9.81);
  SigmaState sigma_state;
  SigmaMeasurement m;
  m.detected = true;
  m.d = 6.0;
  m.has_d_dot = true;
  m.d_dot = -1.0;
  VelocityControllerInput in;
  in.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 1, 0).normalized()));
  in.xdot_I = Eigen::Vector3d(1.0, 0.2, 0.0);
  VelocityReference stick;
  stick.xdot = Eigen::Vector3d(5, 0, 0);
  const Eigen::Vector3d omega(0.1, -0.2, 0.0);
  for (auto _ : state) {
    const SigmaOutput sigma = sigma_filter.Evaluate(sigma_state, m);
    in.reference = ModifyReference(stick, {AvoidanceTerm{-Eigen::Vector3d::UnitX(), sigma}});
    in.F_e_I = observer_state.F_hat;
    in.F_e_dot_I = observer_state.F_dot_hat;
    const VelocityControllerOutput out = controller.Compute(controller_state, in);
    const Eigen::Vector3d torque = inner_loop.Compute(omega, out.omega_d_B);
    observer_state = observer.Step(observer_state, in.xdot_I, in.q_IB, out.thrust, 1e-3);
    sigma_state = sigma_filter.Step(sigma_state, m, 1e-3);
    controller_state = VelocityController::Step(controller_state, out, 1e-3);
    benchmark::DoNotOptimize(torque);
  }
}
BENCHMARK(BM_ControllerStep);

void BM_DynamicsStepRk4(benchmark::State& state) {
  const RigidBodyDynamics dynamics(VehicleParams{});
  RigidBodyState body;
  body.v_B = Eigen::Vector3d(3.0, 0.5, 0.0);
  body.w_B = Eigen::Vector3d(0.1, 0.2, 0.0);
  const ActuatorInput input{24.5, Eigen::Vector3d(0.001, 0.0, 0.0)};
  const Eigen::Vector3d wind(1.0, 0.0, 0.0);
  for (auto _ : state) {
    RigidBodyState next = dynamics.Step(body, input, wind, 1e-3);
    benchmark::DoNotOptimize(next);
  }
}
BENCHMARK(BM_DynamicsStepRk4);

// The whole 100 s Simulation 1 at 1 kHz; "real_time_factor" = simulated s per wall s.
void BM_PaperSimulation1(benchmark::State& state) {
  const WallScenario scenario = MakePaperSimulation("sim1").runs.front();
  const FlightStackConfig stack = PaperFlightStack();
  for (auto _ : state) {
    WallSimulationResult result = RunWallSimulation(scenario, stack, SectionVStick);
    benchmark::DoNotOptimize(result.min_d);
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      scenario.duration * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperSimulation1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
