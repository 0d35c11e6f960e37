// SPDX-License-Identifier: MIT
#pragma once
// Simulated twin of the gyrobike cradle prototype: the Lagrange multibody (GyrobikeModel) plus
// the hardware around it, integrated with Boost.Odeint's runge_kutta4 in fixed sub-steps of at
// most plant.max_step within each control period.
//
// Hardware modelled:
//  - gimbal drive: DC motor + gearbox (ratio N) with a rate servo; gimbal-side motor inertia
//    N^2 J_motor, torque limit N * motor_torque_max, rate limit, soft angle limit; the gearbox
//    output beta drives the cage through a mesh spring/damper with a dead band (backlash):
//    with the play open the gimbal is free and precesses under the gyroscopic torque;
//  - wheel motor: speed loop with torque limit; the wheel speed Omega is a state;
//  - cradle latch (actuator "release"): held, phi is fixed (phi_dot = 0); released, free roll;
//  - mechanical roll stops at +-plant.roll_stop (one-sided spring/damper);
//  - imperfections behind plant.imperfections: backlash (plant.backlash_deg half play), gimbal
//    reading noise (Gauss-Markov, 2 sigma = plant.gimbal_noise_deg, correlation time
//    plant.gimbal_noise_tau), umbilical-cable torque -mgl sin(cable_offset) (moves the upright
//    equilibrium to +cable_offset), IMU angle/rate noise and bias; seeded mt19937_64
//    (plant.noise_seed), reseeded at activate(): runs are deterministic;
//  - plant.roll_disturbance: an external roll torque (for disturbance-rejection sequences).
//
// Sensors (SI): phi [rad] (IMU), phi_dot [rad/s] (IMU gyro), alpha [rad] (gimbal
// encoder on the cage side: reads alpha, plus the reading noise), alpha_dot [rad/s] (servo
// tachometer on the gearbox output: reads beta_dot, so inside the play it misses the cage),
// Omega [rad/s] (wheel motor speed). Actuators: alpha_dot_cmd [rad/s] (servo set-point),
// Omega_cmd [rad/s] (wheel loop set-point), release [0/1] (cradle latch open when > 0.5).
// Extra signals: plant.* truth (see describeSignals).
//
// Thread: lifecycle on the owner thread; read/write/advance/onParameter/fillSignals on the
// control thread (no allocation, noexcept).

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "core/rig/sim_device_base.h"
#include "core/rigs/gyrobike/gyrobike_model.h"
#include "core/rigs/gyrobike/gyrobike_params.h"

namespace cmg::core::gyrobike {

/// Integrated state: phi, alpha, phi_dot, alpha_dot, Omega, beta (gearbox output angle, rad),
/// beta_dot (rad/s).
using SimState = std::array<double, 7>;

/// Forces acting on the multibody and drive train at one state (used by the integrator and by
/// the published signals).
struct DriveForces {
  GeneralizedForces q;     ///< on (phi, alpha, psi), N*m
  double motor = 0.0;      ///< servo torque on the gearbox output, N*m
  double mesh = 0.0;       ///< mesh torque gearbox -> cage, N*m
  double beta_ddot = 0.0;  ///< rad/s^2
};

class GyrobikeSimDevice final : public OdeSimDevice<SimState> {
 public:
  GyrobikeSimDevice();

  /// setInitial: names phi, phi_dot, alpha, alpha_dot, Omega (SI). Throws InputError otherwise.
  /// activate: restarts the plant from the initial state (cradle latched, wheel at
  /// plant.wheel_speed unless Omega was set), reseeds the noise and restarts the tick count
  /// (health().framesReceived).
  /// syncToMeasurement: phi phi_dot alpha alpha_dot Omega = the measurement; the gearbox output
  /// (beta, beta_dot) is put at the cage (mesh closed, the play centred); the latch and commands
  /// are kept.
  CMGLAB_SIM_DEVICE_OVERRIDES;

  // ---- for tests and benchmarks (owner or control thread) ----
  const GyrobikeParams& params() const { return p_; }
  bool latched() const { return latched_; }
  /// Forces at state `x` with the held commands (pure).
  DriveForces forces(const SimState& x) const noexcept;
  /// Time derivative of the state (the ODE right-hand side).
  void derivative(const SimState& x, SimState& dxdt) const noexcept;

 private:
  double gaussian() noexcept;
  void refreshCableTorque() noexcept;

  GyrobikeParams p_;
  GyrobikeParamBinding binding_;
  double period_ = 1e-3;
  bool omegaInitialSet_ = false;
  bool latched_ = true;
  double cmdRate_ = 0.0;
  double cmdOmega_ = 0.0;
  double cableTorque_ = 0.0;  // −m g l sin(cable_offset), N·m (refreshCableTorque)
  double lastRead_ = 0.0;
  double gimbalNoise_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace cmg::core::gyrobike
