#pragma once
// The avoidance term sigma of eq. (10), x_dot_r = x_dot_xi + sigma n0, in every variant of the
// paper. The controller (8) needs sigma, sigma_dot and sigma_ddot (x_r^(3) enters gamma_dot);
// each mode supplies them as far as its measurements allow and sets the rest to zero:
//
//  mode                    state       sigma           sigma_dot         sigma_ddot
//  kStatic    (Thm. 1)     none        chi(d)          chi'(d) d_dot     chi'' d_dot^2 + chi' d_ddot
//  kFirstOrder (15, L. 1)  sigma       state           -k sigma + chi(d) -k sigma_dot + chi'(d) d_dot
//  kSecondOrder (Sec. III) sigma, s'   state           state             -2 xi w0 s' - w0^2 s + chi(d)
//  kOpticalFlow (16, L. 2) sigma, rho  state           -k sigma + chi(e^rho)  -k sigma_dot - chi'(e^rho) e^rho phi_perp
//  kTelemetryOpticalFlow   sigma       as kFirstOrder with d from telemetry and d_dot = -phi_perp d
//
// A derivative whose inputs are not measured is supplied as 0: kStatic without d_dot gives
// sigma_dot = sigma_ddot = 0 (Simulation 2, case 2); kFirstOrder without d_dot gives
// sigma_ddot = 0 (Simulation 2, case 1); kStatic without d_ddot drops the chi' d_ddot term.
// The filter states always evolve by their exact ODEs; only what the controller is told changes.
//
// While the obstacle is not detected chi's input is treated as beyond d* (chi = chi' = 0), so
// sigma decays through its filter. The optical-flow mode starts rho = 0 at the first detection
// (so d(0) in Lemma 2 is the distance at first detection) and holds rho while undetected.

#include <memory>
#include <string>

#include "control/chi_function.h"

namespace hoverguard {

enum class SigmaMode { kStatic, kFirstOrder, kSecondOrder, kOpticalFlow, kTelemetryOpticalFlow };

// "static", "first_order", "second_order", "optical_flow", "telemetry_optical_flow".
const char* SigmaModeName(SigmaMode mode);
// Throws std::invalid_argument naming `path` and the text when it is none of the names above.
SigmaMode ParseSigmaMode(const std::string& path, const std::string& text);

struct SigmaFilterParams {
  SigmaMode mode = SigmaMode::kFirstOrder;
  double kappa = 8.0;  // [1/s] > 0, eqs. (15), (16)
  // Second-order filter sigma'' + 2 xi w0 sigma' + w0^2 sigma = chi(d). Its equilibrium is
  // chi(d_e) = w0^2 eta; the default w0^2 = 8 = kappa gives Lemma 1's d_e. Linearised with
  // d_dot = sigma - eta, the loop s^3 + 2 xi w0 s^2 + w0^2 s - chi'(d_e) is stable only if
  // 2 xi w0^3 > -chi'(d_e): on Section V's profile (chi'(2.5 m) = -64) xi must exceed 1.41.
  // Measured: xi = 1 and 1.5 diverge at eta = 20; the default xi = 2 keeps d >= 0.87 m.
  double xi = 2.0;                     // [-] > 0
  double omega0 = 2.8284271247461903;  // [rad/s] > 0
  // chi is evaluated at max(d, d_floor) so that a measured d <= 0 (a collision) stays finite.
  double d_floor = 1e-3;  // [m] > 0
  void Validate(const std::string& path) const;
};

struct SigmaState {
  double sigma = 0.0;      // sigma(0) = 0 in (15), (16) and the second-order filter
  double sigma_dot = 0.0;  // second-order filter only
  double rho = 0.0;        // optical flow only: rho = ln(d / d(0)), eq. (16)
  bool rho_started = false;
};

// What the sensors give about one plane at one instant.
struct SigmaMeasurement {
  bool detected = false;  // false: the obstacle is out of the sensor's range
  double d = 0.0;         // [m] telemetric distance (all modes but kOpticalFlow)
  bool has_d_dot = false;
  double d_dot = 0.0;     // [m/s] <x_dot, n0>
  bool has_d_ddot = false;
  double d_ddot = 0.0;    // [m/s^2] <x_ddot, n0>, kStatic only (Theorem 1, H.1)
  double phi_perp = 0.0;  // [1/s] normal optical flow -d_dot/d (optical-flow modes)
};

struct SigmaOutput {
  double sigma = 0.0;
  double sigma_dot = 0.0;
  double sigma_ddot = 0.0;
};

class SigmaFilter {
 public:
  // Validates params with path "sigma"; chi must not be null.
  SigmaFilter(const SigmaFilterParams& params, std::shared_ptr<const ChiFunction> chi);

  // sigma and the derivatives the controller is given, per the table above.
  SigmaOutput Evaluate(const SigmaState& state, const SigmaMeasurement& measurement) const;
  // Advances the filter state by dt (forward Euler on the mode's ODE; a no-op for kStatic).
  SigmaState Step(const SigmaState& state, const SigmaMeasurement& measurement, double dt) const;

  const SigmaFilterParams& params() const { return params_; }
  const ChiFunction& chi() const { return *chi_; }

 private:
  struct ChiTerms {
    double chi = 0.0;        // chi(d)
    double chi_rate = 0.0;   // d/dt chi(d) = chi'(d) d_dot, 0 when d_dot is unknown
    bool has_rate = false;
  };
  ChiTerms Terms(const SigmaState& state, const SigmaMeasurement& measurement) const;

  SigmaFilterParams params_;
  std::shared_ptr<const ChiFunction> chi_;
};

}  // namespace hoverguard
