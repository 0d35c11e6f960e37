#pragma once
// The simulated twin of the picosat bench: PicosatPlant integrated with Boost.Odeint
// (runge_kutta4, fixed sub-steps of at most plant.max_step inside each control period), driven by
// the gimbal servo chosen by plant.gimbal_model (ideal rate servo, or the DC-motor drive when the
// drive library is built in).
//
// Sensors  (SI): q0 q1 q2 q3 (scalar first, body→inertial), wx wy wz (rad/s, body),
//                delta1..delta4 (rad), delta_dot1..delta_dot4 (rad/s),
//                ambs1..ambs3 (AMBS mass positions along their arms from nominal, m)
//                With plant.gimbal_model = motor the gimbal angles are what the motor-shaft
//                encoders count: floor(δ / q) q, q = 2π / (motor.encoder_cpr · motor.gear_ratio).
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

#include <memory>

#include "core/rig/sim_device_base.h"
#include "core/rigs/picosat/picosat_params.h"
#include "core/rigs/picosat/picosat_plant.h"

namespace cmg::core::picosat {

class PicosatSimDevice final : public SimDeviceBase {
 public:
  PicosatSimDevice();
  ~PicosatSimDevice() override;

  static DeviceLayout layout();

  /// Builds the plant and its gimbal servo (plant.gimbal_model) from `params`, resets the initial
  /// state to rest and restarts the tick count (health().framesReceived; activate() keeps it).
  void configure(const ParameterRegistry& params, double controlPeriod_s) override;
  void setInitial(std::string_view signal, double value) override;
  void activate() override;
  ReadStatus read(double t, double* sensors) noexcept override;
  void write(double t, const double* actuators) noexcept override;
  void advance(double dt) noexcept override;
  void onParameter(std::size_t index, double value) noexcept override;
  void describeSignals(SignalLayout& layout) const override;
  void fillSignals(double* out) const noexcept override;

  /// The plant and its state (tests and benchmarks).
  const PicosatPlant& plant() const { return plant_; }
  const PicosatPlant::State& state() const { return x_; }
  double time() const { return t_; }

 private:
  PicosatPlant plant_;
  std::unique_ptr<GimbalServo> servo_;
  std::vector<ParamTarget> bindings_;
  PicosatPlant::State initial_{};
  PicosatPlant::State x_{};
  PicosatPlant::Outputs outputs_;
  double t_ = 0.0;
  double maxStep_ = 1e-3;
  double halfStroke_ = 0.05;   // m
  double encoderAngle_ = 0.0;  // rad per gimbal count (motor model), 0: not quantised
  bool configured_ = false;
};

}  // namespace cmg::core::picosat
