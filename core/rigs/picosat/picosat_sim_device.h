// SPDX-License-Identifier: MIT
#pragma once
// The simulated twin of the picosat bench: PicosatPlant integrated by the classic RK4 (the
// arithmetic of Boost.Odeint's runge_kutta4, fixed sub-steps of at most plant.max_step inside
// each control period), driven by
// the gimbal servo chosen by plant.gimbal_model (ideal rate servo, or the DC-motor drive when the
// drive library is built in).
//
// Sensors  (SI): q0 q1 q2 q3 (scalar first, body→inertial), wx wy wz (rad/s, body),
//                delta1..delta4 (rad), delta_dot1..delta_dot4 (rad/s),
//                ambs1..ambs3 (AMBS mass positions along their arms from nominal, m)
//                With plant.gimbal_model = motor the gimbal angles are what the motor-shaft
//                encoders count: q floor(δ / q + φ_i), q = 2π / (motor.encoder_cpr ·
//                motor.gear_ratio), φ_i ∈ [0, 1) where δ = 0 lies within a count
//                (motor.encoder_phase; -1, the default: drawn per unit from plant.noise_seed).
//                With φ = 0 every unit would start on a count edge, so a unit stepped downwards
//                counted at once and one stepped upwards a whole count later: the
//                identification then depended on the step direction.
//                With sensor.noise: wx wy wz carry white noise of sensor.gyro_noise_density ·
//                √(rate/2) per sample plus sensor.gyro_bias, and q is rotated by a small random
//                rotation of sensor.attitude_noise (1 σ per body axis); seeded by plant.noise_seed
//                at activate(), so runs stay deterministic.
// Actuators(SI): delta_dot_cmd1..delta_dot_cmd4 (gimbal rate commands, rad/s),
//                ambs_cmd1..ambs_cmd3 (mass position commands, m; clipped to ±ambs.stroke_m/2,
//                non-finite keeps the previous command)
// Initial values (setInitial): any sensor name, plus yaw pitch roll (rad, z-y-x; sets q);
//                the masses' servos start holding their initial positions.
// Extra signals: plant.Hi_x/y/z (total angular momentum, inertial, N·m·s),
//                plant.tau_cmg_x/y/z (cluster torque on the platform, body, N·m),
//                plant.tau_ext_x/y/z (gravity + bearing damping, body, N·m),
//                plant.h_rotor1..4 (rotor momenta, N·m·s), plant.gimbal_torque1..4 (N·m),
//                plant.com_x/y/z (true centre-of-mass offset with the masses where they are,
//                body, m), plant.tau_mass_x/y/z (reaction torque of the moving masses, N·m).
//
// Thread: see core/rig/device.h.

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "core/rig/sim_device_base.h"
#include "core/rigs/picosat/picosat_params.h"
#include "core/rigs/picosat/picosat_plant.h"

namespace cmg::core::picosat {

class PicosatSimDevice final : public OdeSimDevice<PicosatPlant::State> {
 public:
  PicosatSimDevice();
  ~PicosatSimDevice() override;

  static DeviceLayout layout();

  /// configure: builds the plant and its gimbal servo (plant.gimbal_model) from `params`,
  /// resets the initial state to rest and restarts the tick count (health().framesReceived;
  /// activate() keeps it). setInitial: see the header comment ("Initial values").
  /// syncToMeasurement: every sensed state = the measurement (q renormalised; each gimbal
  /// servo's internal state at rest at the measured angle); the mass targets and gimbal commands
  /// are kept.
  CMGLAB_SIM_DEVICE_OVERRIDES;

  /// The plant and its state (tests and benchmarks).
  const PicosatPlant& plant() const { return plant_; }
  /// Start position of gimbal i's encoder within a count (motor.encoder_phase), counts.
  double encoderPhase(std::size_t i) const { return encoderPhase_.at(i); }

 private:
  PicosatPlant plant_;
  std::unique_ptr<GimbalServo> servo_;
  std::vector<ParamTarget> bindings_;
  PicosatPlant::Outputs outputs_;
  // The state terms of x_ (valid while x_ and the plant parameters are those they were computed
  // for), and the RK4 stages (members: the control thread does not allocate).
  PicosatPlant::StateTerms terms_;
  bool termsValid_ = false;
  PicosatPlant::State k1_{}, k2_{}, k3_{}, k4_{}, xs_{};
  double maxStep_ = 1e-3;
  double halfStroke_ = 0.05;              // m
  double encoderAngle_ = 0.0;             // rad per gimbal count (motor model), 0: not quantised
  std::array<double, 4> encoderPhase_{};  // counts, in [0, 1): see the header comment
  bool noise_ = false;                    // sensor.noise
  double gyroSigma_ = 0.0;                // rad/s per sample
  double gyroBias_ = 0.0;                 // rad/s
  double attitudeSigma_ = 0.0;            // rad
  std::uint64_t seed_ = 1;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool configured_ = false;
};

}  // namespace cmg::core::picosat
