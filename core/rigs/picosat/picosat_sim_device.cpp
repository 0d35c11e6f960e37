// SPDX-License-Identifier: MIT
#include "core/rigs/picosat/picosat_sim_device.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "core/common/errors.h"
#include "core/rigs/picosat/attitude_math.h"
#include "core/rigs/picosat/ideal_rate_servo.h"
#ifdef CMGLAB_PICOSAT_HAS_DRIVE
#include "core/rigs/picosat/drive/gimbal_drive_params.h"
#endif

namespace cmg::core::picosat {
namespace {

using State = PicosatPlant::State;

constexpr std::size_t kSensors = 18;
const char* const kSensorNames[kSensors] = {
    "q0",         "q1",         "q2",         "q3",     "wx",     "wy",
    "wz",         "delta1",     "delta2",     "delta3", "delta4", "delta_dot1",
    "delta_dot2", "delta_dot3", "delta_dot4", "ambs1",  "ambs2",  "ambs3"};
// State index of each sensor channel.
const std::size_t kSensorState[kSensors] = {0,
                                            1,
                                            2,
                                            3,
                                            4,
                                            5,
                                            6,
                                            7,
                                            8,
                                            9,
                                            10,
                                            11,
                                            12,
                                            13,
                                            14,
                                            PicosatPlant::kAmbs,
                                            PicosatPlant::kAmbs + 1,
                                            PicosatPlant::kAmbs + 2};

}  // namespace

PicosatSimDevice::PicosatSimDevice() = default;
PicosatSimDevice::~PicosatSimDevice() = default;

DeviceLayout PicosatSimDevice::layout() {
  DeviceLayout l;
  // Physical ranges (physical_ranges.h): a unit quaternion's components with margin for an
  // unnormalised estimate; rates from their software limits; gimbals turn without stops (24 h at
  // twice the widest rate limit, with margin); the masses within twice the widest ambs.stroke_m.
  for (int i = 0; i < 4; ++i)
    l.sensors.push_back({kSensorNames[i], "", "attitude quaternion", 1.5});
  for (int i = 4; i < 7; ++i) l.sensors.push_back({kSensorNames[i], "rad/s", "body rate"});
  for (int i = 7; i < 11; ++i) l.sensors.push_back({kSensorNames[i], "rad", "gimbal angle", 1e8});
  for (int i = 11; i < 15; ++i) l.sensors.push_back({kSensorNames[i], "rad/s", "gimbal rate"});
  for (int j = 15; j < 18; ++j) {
    l.sensors.push_back(
        {kSensorNames[j], "m", "AMBS mass position along its arm from nominal", 1.0});
  }
  for (int i = 1; i <= 4; ++i) {
    l.actuators.push_back({"delta_dot_cmd" + std::to_string(i), "rad/s", "gimbal rate command"});
  }
  for (int j = 1; j <= 3; ++j) {
    l.actuators.push_back({"ambs_cmd" + std::to_string(j), "m",
                           "AMBS mass position command along its arm from nominal"});
  }
  return l;
}

void PicosatSimDevice::configure(const ParameterRegistry& params, double controlPeriod_s) {
  if (!(controlPeriod_s > 0.0)) {
    throw ConfigError("picosat sim: control period " + std::to_string(controlPeriod_s) +
                      " s must be > 0");
  }
  const std::size_t model = static_cast<std::size_t>(params.value("plant.gimbal_model"));
  const std::string modelName = params.spec(params.indexOf("plant.gimbal_model")).choices.at(model);
  encoderAngle_ = 0.0;
  if (modelName == "motor") {
#ifdef CMGLAB_PICOSAT_HAS_DRIVE
    servo_ = makeMotorGimbalServo();
    encoderAngle_ = drive::driveParamsFromRegistry(params).countAngle();
#else
    throw ConfigError(
        "plant.gimbal_model = motor: this build has no gimbal DC-motor drive model "
        "(core/rigs/picosat/drive/ is not built in); use plant.gimbal_model=ideal");
#endif
  } else {
    servo_ = std::make_unique<IdealRateServo>();
  }
  if (servo_->internalStates() > GimbalServo::kMaxInternalStates) {
    throw ConfigError(std::string("picosat sim: gimbal servo '") + servo_->model() + "' needs " +
                      std::to_string(servo_->internalStates()) + " internal states, at most " +
                      std::to_string(GimbalServo::kMaxInternalStates) + " are supported");
  }
  servo_->configure(params);
  plant_.configure(plantParamsFrom(params), servo_.get());
  bindings_ = bindParameters(params);
  maxStep_ = params.value("plant.max_step");
  noise_ = params.value("sensor.noise") != 0.0;
  gyroSigma_ = params.value("sensor.gyro_noise_density") * std::sqrt(0.5 / controlPeriod_s);
  gyroBias_ = params.value("sensor.gyro_bias");
  attitudeSigma_ = params.value("sensor.attitude_noise");
  seed_ = static_cast<std::uint64_t>(params.value("plant.noise_seed"));
  {
    // The encoders' start positions within a count: given, or one uniform draw per unit from
    // the run's seed (deterministic). Drawn here, on the owning thread.
    const double phase = params.value("motor.encoder_phase");
    std::mt19937_64 rng(static_cast<std::uint64_t>(params.value("plant.noise_seed")));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (double& f : encoderPhase_) {
      const double draw = uniform(rng);
      f = phase >= 0.0 ? phase : draw;
    }
  }
  halfStroke_ = 0.5 * ambsConfigFrom(params).stroke;
  initial_ = plant_.restState(Vector4::Zero());
  x_ = initial_;
  termsValid_ = false;
  t_ = 0.0;
  resetTicks();
  configured_ = true;
}

void PicosatSimDevice::setInitial(std::string_view signal, double value) {
  if (!configured_) throw ConfigError("picosat sim: setInitial before configure");
  if (!std::isfinite(value)) {
    throw InputError("initial value of " + std::string(signal) + " is not a finite number");
  }
  if (const std::optional<std::size_t> sensor = indexOfName(kSensorNames, signal)) {
    const std::size_t i = *sensor;
    if (i >= 15 && std::fabs(value) > halfStroke_) {
      throw InputError("initial value of " + std::string(signal) + " = " + std::to_string(value) +
                       " m is outside the stroke (|s| <= " + std::to_string(halfStroke_) +
                       " m, ambs.stroke_m / 2)");
    }
    initial_[kSensorState[i]] = value;
    if (i >= 7 && i < 11 && servo_) {
      servo_->initialInternal(
          i - 7, value,
          &initial_[PicosatPlant::kServo + (i - 7) * GimbalServo::kMaxInternalStates]);
    }
    return;
  }
  if (signal == "yaw" || signal == "pitch" || signal == "roll") {
    Eigen::Quaterniond q(initial_[0], initial_[1], initial_[2], initial_[3]);
    Eigen::Vector3d e = eulerFromQuaternion(q.normalized());
    if (signal == "yaw") e[0] = value;
    if (signal == "pitch") e[1] = value;
    if (signal == "roll") e[2] = value;
    q = quaternionFromEuler(e[0], e[1], e[2]);
    initial_[0] = q.w();
    initial_[1] = q.x();
    initial_[2] = q.y();
    initial_[3] = q.z();
    return;
  }
  throw InputError("picosat: unknown initial value '" + std::string(signal) +
                   "' (q0..q3, wx wy wz, delta1..4, delta_dot1..4, ambs1..3, yaw pitch roll)");
}

void PicosatSimDevice::activate() {
  if (!configured_) throw ConfigError("picosat sim: activate before configure");
  x_ = initial_;
  PicosatPlant::normalise(x_);
  if (plant_.params().bench == BenchMode::Yaw) {
    x_[PicosatPlant::kW] = x_[PicosatPlant::kW + 1] = 0.0;  // the bearing allows yaw only
  }
  t_ = 0.0;
  plant_.setCommand(Vector4::Zero());
  // The masses' servos hold them where they start.
  plant_.setMassTargets(Eigen::Vector3d(x_[PicosatPlant::kAmbs], x_[PicosatPlant::kAmbs + 1],
                                        x_[PicosatPlant::kAmbs + 2]));
  plant_.stateTerms(x_, terms_);
  termsValid_ = true;
  plant_.derivative(x_, terms_, k1_, t_, &outputs_);
  // The sensor-noise stream restarts with every run (seed + a fixed offset, so it is not the
  // stream the encoder phases were drawn from).
  rng_.seed(seed_ + 0x9e3779b97f4a7c15ULL);
  normal_.reset();
}

ReadStatus PicosatSimDevice::read(double /*t*/, double* sensors) noexcept {
  for (std::size_t i = 0; i < kSensors; ++i) sensors[i] = x_[kSensorState[i]];
  if (encoderAngle_ > 0.0) {
    // DC-motor drive: the gimbal angle is what the motor-shaft encoder counts (whole counts from
    // where the unit started within a count; the motor model has no gear play here).
    for (std::size_t i = 7; i < 11; ++i) {
      const double phase = encoderPhase_[i - 7];
      sensors[i] = std::floor(sensors[i] / encoderAngle_ + phase + 1e-9) * encoderAngle_;
    }
  }
  if (noise_) {
    // Draw in a fixed order every tick so the stream does not depend on values.
    for (std::size_t a = 4; a < 7; ++a) sensors[a] += gyroBias_ + gyroSigma_ * normal_(rng_);
    const Eigen::Vector3d e(attitudeSigma_ * normal_(rng_), attitudeSigma_ * normal_(rng_),
                            attitudeSigma_ * normal_(rng_));
    const Eigen::Quaterniond q =
        (Eigen::Quaterniond(sensors[0], sensors[1], sensors[2], sensors[3]) *
         Eigen::Quaterniond(1.0, 0.5 * e.x(), 0.5 * e.y(), 0.5 * e.z()).normalized())
            .normalized();
    sensors[0] = q.w();
    sensors[1] = q.x();
    sensors[2] = q.y();
    sensors[3] = q.z();
  }
  countTick();
  return ReadStatus::Ok;
}

void PicosatSimDevice::write(double /*t*/, const double* actuators) noexcept {
  Vector4 cmd;
  for (int i = 0; i < 4; ++i) cmd[i] = std::isfinite(actuators[i]) ? actuators[i] : 0.0;
  plant_.setCommand(cmd);
  // Mass position commands: clipped to the stroke (the linear motors' end stops); a non-finite
  // command keeps the previous target.
  Eigen::Vector3d targets = plant_.massTargets();
  for (int j = 0; j < 3; ++j) {
    const double v = actuators[4 + j];
    if (std::isfinite(v)) targets[j] = std::clamp(v, -halfStroke_, halfStroke_);
  }
  plant_.setMassTargets(targets);
}

void PicosatSimDevice::advance(double dt) noexcept {
  if (!(dt > 0.0)) return;
  // Classic RK4 with the arithmetic of Boost.Odeint's runge_kutta4 (the same stage states and
  // the same weighted sum, term by term), written out so that the first stage reuses the state
  // terms of the outputs evaluation that ended the previous period: the same state, only the
  // commands differ (see PicosatPlant::StateTerms).
  const int n = substepsOf(dt, maxStep_);
  const double h = dt / n;
  const double dh = h / 2.0, dt6 = h / 6.0, dt3 = h / 3.0;
  // Element-wise vector expressions (packed SSE2 with a scalar tail for the odd size): the same
  // IEEE operation per element as odeint's loops, x + a k (1·x is x), summed left to right.
  using Vec = Eigen::Map<Eigen::Matrix<double, PicosatPlant::kStateSize, 1>>;
  Vec x(x_.data()), xs(xs_.data()), k1(k1_.data()), k2(k2_.data()), k3(k3_.data()), k4(k4_.data());
  for (int step = 0; step < n; ++step) {
    if (!termsValid_) plant_.stateTerms(x_, terms_);
    plant_.derivative(x_, terms_, k1_, t_);
    xs = x + dh * k1;
    plant_.derivative(xs_, k2_, t_ + dh);
    xs = x + dh * k2;
    plant_.derivative(xs_, k3_, t_ + dh);
    xs = x + h * k3;
    plant_.derivative(xs_, k4_, t_ + h);
    x = x + dt6 * k1 + dt3 * k2 + dt3 * k3 + dt6 * k4;
    t_ += h;
    PicosatPlant::normalise(x_);
    termsValid_ = false;
  }
  plant_.stateTerms(x_, terms_);
  termsValid_ = true;
  plant_.derivative(x_, terms_, k1_, t_, &outputs_);
}

void PicosatSimDevice::onParameter(std::size_t index, double value) noexcept {
  termsValid_ = false;  // the state terms depend on the plant parameters
  if (servo_) servo_->onParameter(index, value);
  if (index < bindings_.size()) {
    applyParameter(bindings_[index], value, &plant_.mutableParams(), nullptr, nullptr);
  }
}

bool PicosatSimDevice::syncToMeasurement(const double* sensors) noexcept {
  for (std::size_t i = 0; i < kSensors; ++i) {
    if (!std::isfinite(sensors[i])) return false;
  }
  for (std::size_t i = 0; i < kSensors; ++i) x_[kSensorState[i]] = sensors[i];
  termsValid_ = false;
  if (servo_) {
    for (std::size_t u = 0; u < 4; ++u)
      servo_->initialInternal(u, sensors[7 + u],
                              &x_[PicosatPlant::kServo + u * GimbalServo::kMaxInternalStates]);
  }
  PicosatPlant::normalise(x_);
  if (plant_.params().bench == BenchMode::Yaw) {
    x_[PicosatPlant::kW] = x_[PicosatPlant::kW + 1] = 0.0;  // the bearing allows yaw only
  }
  return true;
}

void PicosatSimDevice::describeSignals(SignalLayout& l) const {
  for (const char* a : {"x", "y", "z"}) {
    l.add(std::string("plant.Hi_") + a, "N*m*s", "total angular momentum, inertial frame");
  }
  for (const char* a : {"x", "y", "z"}) {
    l.add(std::string("plant.tau_cmg_") + a, "N*m", "torque of the CMG cluster on the platform");
  }
  for (const char* a : {"x", "y", "z"}) {
    l.add(std::string("plant.tau_ext_") + a, "N*m", "gravity and bearing torque on the platform");
  }
  for (int i = 1; i <= 4; ++i) {
    l.add("plant.h_rotor" + std::to_string(i), "N*m*s", "rotor angular momentum");
  }
  for (int i = 1; i <= 4; ++i) {
    l.add("plant.gimbal_torque" + std::to_string(i), "N*m", "gimbal drive torque");
  }
  for (const char* a : {"x", "y", "z"}) {
    l.add(std::string("plant.com_") + a, "m",
          "true centre-of-mass offset from the bearing centre (masses where they are), body");
  }
  for (const char* a : {"x", "y", "z"}) {
    l.add(std::string("plant.tau_mass_") + a, "N*m", "reaction torque of the moving AMBS masses");
  }
}

void PicosatSimDevice::fillSignals(double* out) const noexcept {
  // The terms of x_ from the outputs evaluation (no second sincos per gimbal), when current.
  const Eigen::Vector3d hi =
      termsValid_ ? plant_.inertialMomentum(x_, terms_) : plant_.inertialMomentum(x_);
  for (int a = 0; a < 3; ++a) {
    out[a] = hi[a];
    out[3 + a] = outputs_.clusterTorque[a];
    out[6 + a] = outputs_.externalTorque[a];
  }
  for (std::size_t i = 0; i < 4; ++i) {
    out[9 + i] = x_[PicosatPlant::kRotor + i];
    out[13 + i] = outputs_.gimbalTorque[static_cast<int>(i)];
  }
  for (int a = 0; a < 3; ++a) {
    out[17 + a] = outputs_.comOffset[a];
    out[20 + a] = outputs_.massTorque[a];
  }
}

}  // namespace cmg::core::picosat
