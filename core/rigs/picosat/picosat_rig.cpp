// SPDX-License-Identifier: MIT
#include "core/rigs/picosat/picosat_rig.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/errors.h"
#include "core/rigs/picosat/attitude_math.h"
#include "core/rigs/picosat/picosat_rig_impl.h"
#include "core/rigs/picosat/picosat_sim_device.h"

namespace cmg::core {

std::unique_ptr<Rig> makePicosatRig() {
  return std::make_unique<picosat::PicosatRig>();
}

}  // namespace cmg::core

namespace cmg::core::picosat {
namespace {

constexpr double kRad2Deg = 180.0 / M_PI;
constexpr double kStopRate = 1e-3;  // rad/s: a gimbal slower than this counts as stopped

const char* kExtraSignals[][3] = {
    {"Hx", "N*m*s", "CMG momentum x, body"},
    {"Hy", "N*m*s", "CMG momentum y, body"},
    {"Hz", "N*m*s", "CMG momentum z, body"},
    {"sing_measure", "", "singularity measure sqrt(det(A A^T)), A normalised by h"},
    {"sigma_min", "", "smallest singular value of A/h"},
    {"det_AAT", "", "det(A A^T), A normalised by h"},
    {"sing_dist", "N*m*s", "distance of H to the nearest singular surface point"},
    {"sing_class", "", "class of that point: 0 elliptic, 1 hyperbolic, 2 degenerate"},
    {"sing_kind", "", "surface of that point: 0 external, 1 internal"},
    {"att_err_deg", "deg", "attitude error angle"},
    {"h_sat", "", "momentum saturation |H|/H_max along H"},
    {"torque_error", "N*m", "torque error accepted by the steering law"},
    {"tau_cmd_x", "N*m", "torque demanded of the cluster, body x"},
    {"tau_cmd_y", "N*m", "torque demanded of the cluster, body y"},
    {"tau_cmd_z", "N*m", "torque demanded of the cluster, body z"},
    {"steer_lambda", "", "regularisation used by the steering law"},
    {"yaw", "rad", "yaw (z-y-x Euler)"},
    {"pitch", "rad", "pitch (z-y-x Euler)"},
    {"roll", "rad", "roll (z-y-x Euler)"},
    {"w_norm", "rad/s", "body rate magnitude"},
    {"gimbal_ref1", "rad",
     "gimbal 1 position reference (gimbal_position; else the measured angle)"},
    {"gimbal_ref2", "rad",
     "gimbal 2 position reference (gimbal_position; else the measured angle)"},
    {"gimbal_ref3", "rad",
     "gimbal 3 position reference (gimbal_position; else the measured angle)"},
    {"gimbal_ref4", "rad",
     "gimbal 4 position reference (gimbal_position; else the measured angle)"},
    {"gimbal_err_counts1", "", "gimbal 1 reference minus measured angle, encoder counts"},
    {"gimbal_err_counts2", "", "gimbal 2 reference minus measured angle, encoder counts"},
    {"gimbal_err_counts3", "", "gimbal 3 reference minus measured angle, encoder counts"},
    {"gimbal_err_counts4", "", "gimbal 4 reference minus measured angle, encoder counts"},
};
constexpr std::size_t kExtraCount = sizeof(kExtraSignals) / sizeof(kExtraSignals[0]);

}  // namespace

PicosatRig::PicosatRig()
    : RigBase("picosat", kHold, &twin<PicosatSimDevice>),
      index_(std::make_shared<const SingularPointIndex>()) {
  layout_ = PicosatSimDevice::layout();
  addChannelSignals();
  firstExtra_ = signals_.size();
  for (const auto& s : kExtraSignals) signals_.add(s[0], s[1], s[2]);
  for (std::size_t i = 0; i < AmbsController::kSignalCount; ++i) {
    const char* const* a = AmbsController::signalSpec(i);
    signals_.add(a[0], a[1], a[2]);
  }
  modes_ = {
      {"hold", "hold the attitude at mode entry", {}},
      // Set-point ranges (physical_ranges.h): attitude angles within two turns, gimbal rates as
      // the delta_dot sensors (twice the widest limits.gimbal_rate), the AMBS flags 0/1.
      {"slew",
       "slew to the absolute z-y-x attitude (yaw, pitch, roll in rad)",
       {"yaw", "pitch", "roll"},
       {4 * M_PI, 4 * M_PI, 4 * M_PI}},
      {"idle", "gimbal rates commanded to zero, attitude free", {}},
      {"gimbal_rate",
       "open-loop gimbal rates (rad/s)",
       {"rate1", "rate2", "rate3", "rate4"},
       {200.0, 200.0, 200.0, 200.0}},
      {"gimbal_position",
       "PI position loop per gimbal on encoder counts (set-points delta1..4 in rad; missing: "
       "hold the current angle); gains gimbal_loop.Kc, .Ti, .b",
       {"delta1", "delta2", "delta3", "delta4"}},
      {"ambs_estimate",
       "AMBS: accumulate the centre-of-mass least squares; hold = 1 (default) holds the attitude "
       "at entry with the CMGs, 0 lets the platform swing with the gimbals held; reset = 1 "
       "discards the data gathered so far",
       {"hold", "reset"},
       {1.0, 1.0}},
      {"ambs_balance",
       "AMBS: move the masses to cancel the estimated offset (only its observable part when a "
       "component is unobservable), attitude held",
       {}},
  };
  for (int i = 1; i <= 4; ++i) {
    limits_.push_back({"gimbal rate " + std::to_string(i), "delta_dot" + std::to_string(i),
                       "limits.gimbal_rate"});
  }
  for (const char* a : {"x", "y", "z"}) {
    limits_.push_back({std::string("body rate ") + a, std::string("w") + a, "limits.body_rate"});
  }
  limits_.push_back({"momentum saturation", "h_sat", "limits.momentum_saturation"});
}

void PicosatRig::configure(const ParameterRegistry& params, double dt) {
  if (!(dt > 0.0)) throw ConfigError("picosat: control period must be > 0");
  dt_ = dt;
  plant_ = plantParamsFrom(params);
  steering_ = SteeringLaw(steeringParamsFrom(params));
  attitude_.setInertia(plant_.inertia);
  attitude_.setGains(attitudeGainsFrom(params));
  geometry_ = PyramidGeometry(plant_.beta);
  rateMax_ = params.value("cmg.gimbal_rate_max");
  stopDecel_ = params.value("limits.stop_decel");
  bindings_ = bindParameters(params);
  const auto resolution = static_cast<std::size_t>(params.value("envelope.resolution"));
  // Only the index is kept (positions and kind/class/signs), not the 56-byte envelope points.
  index_ = sharedSingularPointIndex(plant_.beta, plant_.h, resolution);
  nearestTracker_.reset();
  // gimbal_position: encoder resolution and the PI gains (rad/s of rate command per rad).
  double cpr = params.value("gimbal_loop.counts_per_rev");
  if (cpr <= 0.0) cpr = params.value("motor.encoder_cpr") * params.value("motor.gear_ratio");
  countAngle_ = 2.0 * M_PI / cpr;
  loopBinding_.clear();
  loopBinding_.bind(params, "gimbal_loop.Kc", &loopGains_.Kc);
  loopBinding_.bind(params, "gimbal_loop.Ti", &loopGains_.Ti);
  loopBinding_.bind(params, "gimbal_loop.b", &loopGains_.b);
  for (auto& loop : loops_) loop.configure(loopGains_, dt, countAngle_, rateMax_);
  gimbalRef_.setZero();
  ambs_.configure(params, plant_);
  freeSwing_ = false;
  mode_ = kHold;
  target_ = Eigen::Quaterniond::Identity();
  openLoopRates_.setZero();
  lastCommand_.setZero();
  steer_ = SteeringResult{};
  att_ = AttitudeCommand{};
}

void PicosatRig::onParameter(std::size_t index, double value) noexcept {
  if (index >= bindings_.size()) return;
  if (loopBinding_.apply(index, value)) {
    for (auto& loop : loops_) loop.setGains(loopGains_);
    return;
  }
  const ParamTarget t = bindings_[index];
  if (t == ParamTarget::RateMax) {
    rateMax_ = value;
    for (auto& loop : loops_) loop.setLimit(value);
  }
  if (t == ParamTarget::StopDecel) stopDecel_ = value;
  applyParameter(t, value, &plant_, &steering_.params(), &attitude_.gains());
}

PicosatRig::Measured PicosatRig::measure(const double* s) const noexcept {
  Measured m;
  m.q = Eigen::Quaterniond(s[0], s[1], s[2], s[3]);
  const double n = m.q.norm();
  if (n > 0.0 && std::isfinite(n))
    m.q.coeffs() /= n;
  else
    m.q = Eigen::Quaterniond::Identity();
  m.w = Eigen::Vector3d(s[4], s[5], s[6]);
  m.delta = Vector4(s[7], s[8], s[9], s[10]);
  m.rate = Vector4(s[11], s[12], s[13], s[14]);
  m.mass = Eigen::Vector3d(s[kSensorMass], s[kSensorMass + 1], s[kSensorMass + 2]);
  return m;
}

std::int64_t PicosatRig::counts(double angle) const noexcept {
  return static_cast<std::int64_t>(std::llround(angle / countAngle_));
}

Eigen::Vector3d PicosatRig::clusterMomentum(const Measured& m) const noexcept {
  Vector4 hUnit;
  for (std::size_t i = 0; i < 4; ++i) {
    hUnit[static_cast<int>(i)] = plant_.units[i] == UnitState::Failed ? 0.0 : plant_.h;
  }
  return geometry_.rotorDirections(m.delta) * hUnit +
         plant_.gimbalInertia * (geometry_.gimbalAxes() * m.rate);
}

void PicosatRig::enterMode(std::size_t mode, const double* setpoints,
                           const double* sensors) noexcept {
  if (mode >= modes_.size()) return;
  mode_ = mode;
  const Measured m = measure(sensors);
  switch (mode) {
    case kHold:
      target_ = m.q;
      break;
    case kSlew: {
      Eigen::Vector3d e = eulerFromQuaternion(m.q);  // yaw, pitch, roll
      for (int i = 0; i < 3; ++i) {
        if (setpoints && std::isfinite(setpoints[i])) e[i] = setpoints[i];
      }
      target_ = quaternionFromEuler(e[0], e[1], e[2]);
      break;
    }
    case kIdle:
      break;
    case kGimbalPosition:
      for (int i = 0; i < 4; ++i) {
        gimbalRef_[i] = (setpoints && std::isfinite(setpoints[i])) ? setpoints[i] : m.delta[i];
        loops_[static_cast<std::size_t>(i)].reset(counts(m.delta[i]));
      }
      break;
    case kAmbsEstimate: {
      target_ = m.q;
      const double hold = setpoints ? setpoints[0] : NAN;
      const double reset = setpoints ? setpoints[1] : NAN;
      freeSwing_ = std::isfinite(hold) && hold < 0.5;
      ambs_.beginEstimate(std::isfinite(reset) && reset >= 0.5);
      break;
    }
    case kAmbsBalance:
      target_ = m.q;
      ambs_.balance(m.mass);
      break;
    case kGimbalRate:
      for (int i = 0; i < 4; ++i) {
        openLoopRates_[i] = (setpoints && std::isfinite(setpoints[i])) ? setpoints[i] : 0.0;
      }
      break;
    default:
      break;
  }
}

void PicosatRig::update(const TickInput& in, double* actuators, double* signals) noexcept {
  const Measured m = measure(in.sensors);
  Matrix34 hd, cd;
  geometry_.directions(m.delta, hd, cd);
  Vector4 active, hUnit;
  for (std::size_t i = 0; i < 4; ++i) {
    active[static_cast<int>(i)] = plant_.units[i] == UnitState::Enabled ? 1.0 : 0.0;
    hUnit[static_cast<int>(i)] = plant_.units[i] == UnitState::Failed ? 0.0 : plant_.h;
  }
  const Eigen::Vector3d hCmg = hd * hUnit;
  const Matrix34 abar = cd * active.asDiagonal();
  const bool yaw = plant_.bench == BenchMode::Yaw;

  Vector4 cmd = Vector4::Zero();
  att_ = AttitudeCommand{};
  const bool attitudeLoop = mode_ == kHold || mode_ == kSlew || mode_ == kAmbsBalance ||
                            (mode_ == kAmbsEstimate && !freeSwing_);
  if (attitudeLoop) {
    att_ = attitude_.update(m.q, m.w, hCmg, target_, yaw);
    steering_.compute(abar, att_.momentumRate / plant_.h, in.t, steer_);
    cmd = steer_.rates.cwiseProduct(active);
  } else {
    // Still report the singularity measures of the current configuration.
    steering_.compute(abar, Eigen::Vector3d::Zero(), in.t, steer_);
    if (mode_ == kGimbalRate) cmd = openLoopRates_.cwiseProduct(active);
    if (mode_ == kGimbalPosition) {
      for (int i = 0; i < 4; ++i) {
        cmd[i] = loops_[static_cast<std::size_t>(i)].update(gimbalRef_[i], counts(m.delta[i]));
      }
      cmd = cmd.cwiseProduct(active);
    }
  }
  if (mode_ == kAmbsEstimate) ambs_.accumulate(in.t, m.q, m.w, clusterMomentum(m), m.mass);
  if (!ambs_.hasTargets()) {
    ambs_.holdMasses(m.mass);
    ambs_.setHasTargets();
  }
  // Keep the direction of the gimbal-rate vector (and so of the torque) when a unit saturates.
  const double peak = cmd.cwiseAbs().maxCoeff();
  if (peak > rateMax_ && peak > 0.0) cmd *= rateMax_ / peak;
  for (int i = 0; i < 4; ++i) actuators[i] = cmd[i];
  for (int j = 0; j < 3; ++j) actuators[kActuatorMass + j] = ambs_.targets()[j];
  lastCommand_ = cmd;
  if (mode_ != kGimbalPosition) gimbalRef_ = m.delta;
  fillSignals(m, hCmg, actuators, signals);
}

void PicosatRig::linkLostCommands(double* actuators) const noexcept {
  for (std::size_t i = 0; i < kActuatorMass; ++i) actuators[i] = 0.0;
}

bool PicosatRig::updateSafeStop(const TickInput& in, double* actuators, double* signals) noexcept {
  const Measured m = measure(in.sensors);
  const double step = stopDecel_ * in.dt;
  for (int i = 0; i < 4; ++i) {
    const double c = lastCommand_[i];
    lastCommand_[i] = std::abs(c) <= step ? 0.0 : c - std::copysign(step, c);
    actuators[i] = lastCommand_[i];
  }
  // The masses stop where they are (their servos brake at the acceleration limit).
  ambs_.holdMasses(m.mass);
  ambs_.setHasTargets();
  for (int j = 0; j < 3; ++j) actuators[kActuatorMass + j] = m.mass[j];
  gimbalRef_ = m.delta;
  Matrix34 hd, cd;
  geometry_.directions(m.delta, hd, cd);
  Vector4 active, hUnit;
  for (std::size_t i = 0; i < 4; ++i) {
    active[static_cast<int>(i)] = plant_.units[i] == UnitState::Enabled ? 1.0 : 0.0;
    hUnit[static_cast<int>(i)] = plant_.units[i] == UnitState::Failed ? 0.0 : plant_.h;
  }
  steering_.compute(cd * active.asDiagonal(), Eigen::Vector3d::Zero(), in.t, steer_);
  att_ = AttitudeCommand{};
  att_.error = attitudeError(m.q, target_);
  att_.errorAngle = att_.error.norm();
  fillSignals(m, hd * hUnit, actuators, signals);
  return lastCommand_.isZero(0.0) && m.rate.cwiseAbs().maxCoeff() < kStopRate;
}

void PicosatRig::fillSignals(const Measured& m, const Eigen::Vector3d& h, const double* actuators,
                             double* s) noexcept {
  s[0] = m.q.w();
  s[1] = m.q.x();
  s[2] = m.q.y();
  s[3] = m.q.z();
  for (int i = 0; i < 3; ++i) s[4 + i] = m.w[i];
  for (int i = 0; i < 4; ++i) {
    s[kSensorDelta + i] = m.delta[i];
    s[kSensorRate + i] = m.rate[i];
  }
  for (int j = 0; j < 3; ++j) s[kSensorMass + j] = m.mass[j];
  for (std::size_t i = 0; i < kActuatorCount; ++i) s[kSensorCount + i] = actuators[i];
  double* e = s + firstExtra_;
  Vector4 hUnit;
  for (std::size_t i = 0; i < 4; ++i) {
    hUnit[static_cast<int>(i)] = plant_.units[i] == UnitState::Failed ? 0.0 : plant_.h;
  }
  e[0] = h.x();
  e[1] = h.y();
  e[2] = h.z();
  e[3] = std::sqrt(std::max(0.0, steer_.detAAT));
  e[4] = steer_.singularValues[2];
  e[5] = steer_.detAAT;
  // The tracked search: the same point as index_.nearest(h), without a ring search every tick.
  const NearestSingularPoint near = index_->nearest(h, nearestTracker_);
  e[6] = near.distance;
  if (!index_->empty()) {
    e[7] = static_cast<double>(near.cls);
    e[8] = static_cast<double>(near.kind);
  } else {
    e[7] = e[8] = -1.0;
  }
  e[9] = att_.errorAngle * kRad2Deg;
  const double hn = h.norm();
  double hMax = 0.0;
  if (hn > 0.0) {
    const Eigen::Vector3d u = h / hn;
    for (int i = 0; i < 4; ++i) {
      const double gu = geometry_.gimbalAxis(i).dot(u);
      hMax += hUnit[i] * std::sqrt(std::max(0.0, 1.0 - gu * gu));
    }
  }
  e[10] = hMax > 0.0 ? hn / hMax : 0.0;
  e[11] = steer_.errorNorm * plant_.h;
  for (int i = 0; i < 3; ++i) e[12 + i] = att_.bodyTorque[i];
  e[15] = steer_.lambda;
  const Eigen::Vector3d eul = eulerFromQuaternion(m.q);
  e[16] = eul[0];
  e[17] = eul[1];
  e[18] = eul[2];
  e[19] = m.w.norm();
  for (int i = 0; i < 4; ++i) {
    e[20 + i] = gimbalRef_[i];
    e[24 + i] = static_cast<double>(counts(gimbalRef_[i]) - counts(m.delta[i]));
  }
  ambs_.fillSignals(m.q, m.mass, e + kExtraCount);
}

}  // namespace cmg::core::picosat
