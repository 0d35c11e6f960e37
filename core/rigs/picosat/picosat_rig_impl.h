// SPDX-License-Identifier: MIT
#pragma once
// The picosat Rig implementation (see picosat_rig.h for the signals, modes and safe stop).
// Exposed for tests and benchmarks that drive the rig by hand. Thread: see core/rig/rig.h.

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/params/param_binding.h"
#include "core/rig/rig_base.h"
#include "core/rigs/picosat/ambs_controller.h"
#include "core/rigs/picosat/attitude_controller.h"
#include "core/rigs/picosat/drive/gimbal_position_loop.h"
#include "core/rigs/picosat/momentum_envelope.h"
#include "core/rigs/picosat/picosat_params.h"
#include "core/rigs/picosat/singular_point_index.h"
#include "core/rigs/picosat/steering_law.h"

namespace cmg::core::picosat {

class PicosatRig final : public RigBase {
 public:
  enum Mode : std::size_t {
    kHold = 0,
    kSlew = 1,
    kIdle = 2,
    kGimbalRate = 3,
    kGimbalPosition = 4,
    kAmbsEstimate = 5,
    kAmbsBalance = 6
  };
  /// Sensor channels (DeviceLayout order) and actuator channels.
  static constexpr std::size_t kSensorDelta = 7, kSensorRate = 11, kSensorMass = 15,
                               kSensorCount = 18, kActuatorMass = 4, kActuatorCount = 7;

  PicosatRig();

  CMGLAB_RIG_OVERRIDES;
  /// Gimbal rates to zero; the AMBS mass set-points stay where updateSafeStop() held them (a
  /// zero would send the masses to their nominal points, moving the centre of mass).
  void linkLostCommands(double* actuators) const noexcept override;

  /// The singular points sampled at configure (cmg.beta_deg, cmg.h, envelope.resolution),
  /// indexed for sing_dist; its summary() is the envelope's. Valid until the next configure.
  const SingularPointIndex& singularIndex() const { return *index_; }
  const Eigen::Quaterniond& target() const { return target_; }
  /// Gimbal-side angle of one encoder count used by gimbal_position, rad.
  double countAngle() const { return countAngle_; }
  const AmbsController& ambs() const { return ambs_; }

 private:
  struct Measured {
    Eigen::Quaterniond q;
    Eigen::Vector3d w;
    Vector4 delta, rate;
    Eigen::Vector3d mass;  // AMBS mass positions, m
  };
  Measured measure(const double* sensors) const noexcept;
  /// CMG cluster momentum (rotors + gimbal spin) from the measured gimbal angles and rates.
  Eigen::Vector3d clusterMomentum(const Measured& m) const noexcept;
  /// `hCmg` = Σ h_i ĥ_i(δ) of the measured angles (rotors only), computed once per tick.
  void fillSignals(const Measured& m, const Eigen::Vector3d& hCmg, const double* actuators,
                   double* signals) noexcept;
  std::int64_t counts(double angle) const noexcept;

  std::vector<ParamTarget> bindings_;
  PlantParams plant_;
  SteeringLaw steering_;
  AttitudeController attitude_;
  PyramidGeometry geometry_;
  // Shared with other rigs of the process built with the same β, h, resolution (a sweep).
  std::shared_ptr<const SingularPointIndex> index_;
  NearestSingularTracker nearestTracker_;  // candidates near the last full search (sing_dist)
  std::size_t mode_ = kHold;
  Eigen::Quaterniond target_ = Eigen::Quaterniond::Identity();
  Vector4 openLoopRates_ = Vector4::Zero();
  Vector4 lastCommand_ = Vector4::Zero();
  double rateMax_ = 3.0;
  double stopDecel_ = 10.0;
  double dt_ = 1e-3;
  // Per-tick results kept for the signals.
  SteeringResult steer_;
  AttitudeCommand att_;
  std::size_t firstExtra_ = 0;  // index of the first signal after sensors and actuators
  // gimbal_position: PI on encoder counts per gimbal, output = rate command (rad/s).
  std::array<drive::GimbalPositionLoop, 4> loops_;
  drive::PositionLoopGains loopGains_;
  Vector4 gimbalRef_ = Vector4::Zero();
  double countAngle_ = 1e-3;
  ParamBinding loopBinding_;  // gimbal_loop.Kc, .Ti, .b into loopGains_
  // AMBS.
  AmbsController ambs_;
  bool freeSwing_ = false;
};

}  // namespace cmg::core::picosat
