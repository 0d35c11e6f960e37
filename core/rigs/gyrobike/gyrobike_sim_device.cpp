// SPDX-License-Identifier: MIT
#include "core/rigs/gyrobike/gyrobike_sim_device.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/common/errors.h"

namespace cmg::core::gyrobike {
namespace {

enum : std::size_t { kPhi, kAlpha, kPhiDot, kAlphaDot, kOmega, kBeta, kBetaDot };

// The servo's soft angle limit: the rate set-point is bent towards the limit at this rate
// (1/s) so the gearbox output approaches +-gimbal_angle_max without a hard impact.
constexpr double kServoLimitGain = 20.0;
// Coulomb friction is smoothed over this gimbal rate (rad/s) to keep the ODE Lipschitz for the
// fixed-step integrator.
constexpr double kCoulombSmoothing = 0.01;

BodyState bodyOf(const SimState& x) {
  return BodyState{x[kPhi], x[kAlpha], x[kPhiDot], x[kAlphaDot], x[kOmega]};
}

}  // namespace

GyrobikeSimDevice::GyrobikeSimDevice() = default;

void GyrobikeSimDevice::configure(const ParameterRegistry& params, double controlPeriod_s) {
  if (!(controlPeriod_s > 0.0)) {
    throw ConfigError("gyrobike sim: control period " + std::to_string(controlPeriod_s) +
                      " s is not positive");
  }
  binding_.bind(params, p_);
  refreshCableTorque();
  period_ = controlPeriod_s;
  initial_ = SimState{};
  omegaInitialSet_ = false;
}

void GyrobikeSimDevice::setInitial(std::string_view signal, double value) {
  if (!std::isfinite(value)) {
    throw InputError("gyrobike sim: initial value of '" + std::string(signal) + "' is not finite");
  }
  static const char* const names[5] = {"phi", "phi_dot", "alpha", "alpha_dot", "Omega"};
  static const std::size_t stateOf[5] = {kPhi, kPhiDot, kAlpha, kAlphaDot, kOmega};
  const std::optional<std::size_t> i = indexOfName(names, signal);
  if (!i) {
    throw InputError("gyrobike sim: cannot set initial '" + std::string(signal) +
                     "' (known: phi phi_dot alpha alpha_dot Omega)");
  }
  initial_[stateOf[*i]] = value;
  if (stateOf[*i] == kOmega) omegaInitialSet_ = true;
}

void GyrobikeSimDevice::activate() {
  x_ = initial_;
  // Unless told otherwise the wheel is already at speed (the seed's runs start that way).
  if (!omegaInitialSet_) x_[kOmega] = p_.wheel_speed;
  x_[kBeta] = x_[kAlpha];
  x_[kBetaDot] = x_[kAlphaDot];
  latched_ = true;  // the cradle starts held; the rig releases it through the interlock
  x_[kPhiDot] = 0.0;
  cmdRate_ = 0.0;
  cmdOmega_ = x_[kOmega];
  t_ = 0.0;
  lastRead_ = 0.0;
  gimbalNoise_ = 0.0;
  rng_.seed(static_cast<std::uint64_t>(p_.noise_seed));
  normal_.reset();
  resetTicks();
}

double GyrobikeSimDevice::gaussian() noexcept {
  return normal_(rng_);
}

ReadStatus GyrobikeSimDevice::read(double t, double* sensors) noexcept {
  countTick();
  lastRead_ = t;
  double phiNoise = 0.0;
  double rateNoise = 0.0;
  double phiBias = 0.0;
  double rateBias = 0.0;
  double gimbalNoise = 0.0;
  if (p_.imperfections) {
    // Draw in a fixed order every tick so the sequence of numbers does not depend on values.
    phiNoise = p_.imu_noise * gaussian();
    rateNoise = p_.imu_rate_noise * gaussian();
    const double w = gaussian();
    const double sigma = 0.5 * p_.gimbal_noise;
    if (p_.gimbal_noise_tau > 0.0) {
      const double a = std::exp(-period_ / p_.gimbal_noise_tau);
      gimbalNoise_ = a * gimbalNoise_ + std::sqrt(1.0 - a * a) * sigma * w;
    } else {
      gimbalNoise_ = sigma * w;
    }
    gimbalNoise = gimbalNoise_;
    phiBias = p_.imu_bias;
    rateBias = p_.imu_rate_bias;
  }
  sensors[0] = x_[kPhi] + phiBias + phiNoise;
  sensors[1] = x_[kPhiDot] + rateBias + rateNoise;
  sensors[2] = x_[kAlpha] + gimbalNoise;
  sensors[3] = x_[kBetaDot];
  sensors[4] = x_[kOmega];
  return ReadStatus::Ok;
}

void GyrobikeSimDevice::write(double /*t*/, const double* actuators) noexcept {
  cmdRate_ = std::isfinite(actuators[0]) ? actuators[0] : 0.0;
  cmdOmega_ = std::isfinite(actuators[1]) ? actuators[1] : 0.0;
  const bool wantLatched = !(actuators[2] > 0.5);
  if (wantLatched && !latched_) x_[kPhiDot] = 0.0;  // the latch catches the body
  latched_ = wantLatched;
}

DriveForces GyrobikeSimDevice::forces(const SimState& x) const noexcept {
  DriveForces f;
  // Rate servo on the gearbox output: saturated set-point, bent towards the soft angle limit,
  // proportional torque with the motor's torque limit.
  double r = std::clamp(cmdRate_, -p_.gimbal_rate_max, p_.gimbal_rate_max);
  r = std::min(r, kServoLimitGain * (p_.gimbal_angle_max - x[kBeta]));
  r = std::max(r, kServoLimitGain * (-p_.gimbal_angle_max - x[kBeta]));
  const double tMax = p_.driveTorqueMax();
  f.motor = std::clamp(p_.servo_gain * (r - x[kBetaDot]), -tMax, tMax);
  // Gear mesh with dead band: no torque inside the play, a one-sided spring/damper outside it
  // (the damper may not pull the teeth together, hence the sign clamp).
  const double gap = p_.imperfections ? p_.backlash : 0.0;
  const double delta = x[kBeta] - x[kAlpha];
  const double relRate = x[kBetaDot] - x[kAlphaDot];
  if (delta > gap) {
    f.mesh = std::max(0.0, p_.backlash_stiffness * (delta - gap) + p_.backlash_damping * relRate);
  } else if (delta < -gap) {
    f.mesh = std::min(0.0, p_.backlash_stiffness * (delta + gap) + p_.backlash_damping * relRate);
  }
  f.beta_ddot = (f.motor - f.mesh - p_.motor_viscous * x[kBetaDot]) / p_.driveInertia();
  f.q.gimbal = f.mesh - p_.gimbal_viscous * x[kAlphaDot] -
               p_.gimbal_coulomb * std::tanh(x[kAlphaDot] / kCoulombSmoothing);
  f.q.wheel = std::clamp(p_.wheel_gain * (cmdOmega_ - x[kOmega]), -p_.wheel_torque_max,
                         p_.wheel_torque_max) -
              p_.wheel_viscous * x[kOmega];
  double roll = p_.roll_disturbance - p_.roll_viscous * x[kPhiDot];
  if (p_.imperfections) roll += cableTorque_;
  if (x[kPhi] > p_.roll_stop) {
    roll +=
        std::min(0.0, -p_.stop_stiffness * (x[kPhi] - p_.roll_stop) - p_.stop_damping * x[kPhiDot]);
  } else if (x[kPhi] < -p_.roll_stop) {
    roll +=
        std::max(0.0, -p_.stop_stiffness * (x[kPhi] + p_.roll_stop) - p_.stop_damping * x[kPhiDot]);
  }
  f.q.roll = roll;
  return f;
}

void GyrobikeSimDevice::derivative(const SimState& x, SimState& dxdt) const noexcept {
  const DriveForces f = forces(x);
  const Accelerations a = GyrobikeModel::accelerations(p_, bodyOf(x), f.q, latched_);
  dxdt[kPhi] = latched_ ? 0.0 : x[kPhiDot];
  dxdt[kAlpha] = x[kAlphaDot];
  dxdt[kPhiDot] = a.phi_ddot;
  dxdt[kAlphaDot] = a.alpha_ddot;
  dxdt[kOmega] = a.Omega_dot;
  dxdt[kBeta] = x[kBetaDot];
  dxdt[kBetaDot] = f.beta_ddot;
}

void GyrobikeSimDevice::advance(double dt) noexcept {
  if (!(dt > 0.0)) return;
  // Fixed sub-steps: the mesh spring (~100 Hz) and the stops need a step well below the
  // control period; a fixed count keeps the run deterministic and the tick time bounded.
  const double maxStep = std::max(p_.max_step, 1e-6);
  auto system = [this](const SimState& x, SimState& dxdt, double) { derivative(x, dxdt); };
  integrate(system, dt, substepsOf(dt, maxStep));
  if (latched_) x_[kPhiDot] = 0.0;
}

void GyrobikeSimDevice::onParameter(std::size_t index, double value) noexcept {
  ParamGroup group;
  binding_.apply(index, value, p_, group);
  refreshCableTorque();
}

// The cable's roll torque depends on parameters only: computed when one changes, not in each of
// the derivative's evaluations (a sine per evaluation, 40 of them a tick, was a tenth of the
// plant's time). Same expression, so the same value to the bit.
void GyrobikeSimDevice::refreshCableTorque() noexcept {
  cableTorque_ = -p_.mgl() * std::sin(p_.cable_offset);
}

bool GyrobikeSimDevice::syncToMeasurement(const double* sensors) noexcept {
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(sensors[i])) return false;
  }
  x_[kPhi] = sensors[0];
  // Latched, the cradle cannot roll: an IMU rate (noise, bias) must not start it moving.
  x_[kPhiDot] = latched_ ? 0.0 : sensors[1];
  x_[kAlpha] = sensors[2];
  x_[kAlphaDot] = sensors[3];
  x_[kOmega] = sensors[4];
  // The tachometer reads the gearbox output: beta follows the cage, as at activate().
  x_[kBeta] = sensors[2];
  x_[kBetaDot] = sensors[3];
  return true;
}

void GyrobikeSimDevice::describeSignals(SignalLayout& layout) const {
  layout.add("plant.phi", "rad", "true roll angle (simulation)");
  layout.add("plant.phi_dot", "rad/s", "true roll rate (simulation)");
  layout.add("plant.alpha", "rad", "true gimbal (cage) angle (simulation)");
  layout.add("plant.alpha_dot", "rad/s", "true gimbal rate (simulation)");
  layout.add("plant.Omega", "rad/s", "true wheel speed relative to the cage");
  layout.add("plant.beta", "rad", "gearbox output angle; beta - alpha is the backlash play");
  layout.add("plant.tau_motor", "N*m", "gimbal servo torque at the gearbox output");
  layout.add("plant.tau_mesh", "N*m", "torque the gearbox applies to the cage");
  layout.add("plant.tau_wheel", "N*m", "wheel motor torque");
  layout.add("plant.tau_roll", "N*m", "external roll torque (cable, stops, friction, disturbance)");
  layout.add("plant.energy", "J", "kinetic + potential energy of the multibody");
  layout.add("plant.p_roll", "N*m*s", "angular momentum conjugate to phi (about the ground line)");
  layout.add("plant.latched", "", "1 while the cradle latch holds the body");
}

void GyrobikeSimDevice::fillSignals(double* out) const noexcept {
  const DriveForces f = forces(x_);
  const BodyState s = bodyOf(x_);
  out[0] = x_[kPhi];
  out[1] = x_[kPhiDot];
  out[2] = x_[kAlpha];
  out[3] = x_[kAlphaDot];
  out[4] = x_[kOmega];
  out[5] = x_[kBeta];
  out[6] = f.motor;
  out[7] = f.mesh;
  out[8] = f.q.wheel;
  out[9] = f.q.roll;
  out[10] = GyrobikeModel::kineticEnergy(p_, s) + GyrobikeModel::potentialEnergy(p_, s);
  out[11] = GyrobikeModel::rollMomentum(p_, s);
  out[12] = latched_ ? 1.0 : 0.0;
}

}  // namespace cmg::core::gyrobike
