// SPDX-License-Identifier: MIT
#pragma once
// Continuous-time model of the picosat bench: a rigid platform on an air bearing carrying the
// four-unit SGCMG pyramid, full coupled dynamics (RIGS.md Rig 3).
//
// @system PicosatPlant
//   state    q (4, scalar first, body→inertial), ω (3, rad/s, body), δ (4, rad), δ̇ (4, rad/s),
//            rotor momenta h_r (4, N·m·s), servo internal states (4 ×
//            GimbalServo::kMaxInternalStates), AMBS mass displacements s (3, m, along each arm from
//            its nominal point) and rates ṡ (3, m/s)
//   input    gimbal rate commands δ̇_cmd (4, rad/s), AMBS mass position targets s* (3, m), held
//   params   PlantParams (below)
//
// Angular momentum about the bearing centre, body frame:
//   H = J ω + I_g Σ δ̇_i g_i + Σ h_r,i ĥ_i(δ_i) + m Σ ṡ_j (p0_j × d_j)
// (the last term: the AMBS masses moving along their arms, p_j × ṗ_j = ṡ_j p0_j × d_j since the
// arm is straight). J = J(s): the whole platform with gimbals, rotors and the masses at their
// nominal points as rigid bodies (plant.J*), plus the inertia change of the mass moves,
//   ΔJ(s) = m Σ_j [(|p_j|² − |p0_j|²) I − (p_j p_jᵀ − p0_j p0_jᵀ)],   p_j = p0_j + s_j d_j
// (each 20 g mass is a sizeable part of J: a 5 cm move changes J by several per cent), with
//   J̇ = m Σ_j ṡ_j [2 (p_j·d_j) I − (d_j p_jᵀ + p_j d_jᵀ)].
// I_g: gimbal + rotor inertia about the gimbal axis; rotor transverse inertia changes with δ are
// neglected, as in Wie's model.
// Body:    J ω̇ + J̇ ω + I_g Σ δ̈_i g_i = τ_ext − ω × H − Σ ḣ_r,i ĥ_i − Σ h_r,i δ̇_i ĉ_i
//                                       − m Σ s̈_j p0_j × d_j
// Gimbal:  δ̈_i prescribed by the servo (ideal), or I_g(δ̈_i + g_i·ω̇) = T_i − h_r,i g_i·(ω × ĥ_i)
//          (torque-driven servo, e.g. the DC motor); locked and failed units are braked:
//          δ̈_i = −k_brake δ̇_i.
// Rotors:  ḣ_r,i = (h_target,i − h_r,i)/τ_rotor, h_target = cmg.h (0 for a failed unit): the rotor
//          motor reacts on the body, so a unit failing mid-run conserves total momentum.
// AMBS:    each mass on its linear motor's position servo (cascade P–P with limits):
//          ṡ* = clip(k (s* − s), ±v_max),  s̈ = clip(4k (ṡ* − ṡ), ±a_max)  (critically damped, poles
//          −2k)
// τ_ext:   gravity r × (M g_B) with g_B = R(q)ᵀ(0, 0, −g) (free mode only: in yaw mode the bearing
//          carries it), minus bearing damping c ω. r = r0 + (m/M) Σ s_j d_j: the platform's
//          centre-of-mass offset r0 (plant.com_offset_*, masses at their nominal points) shifted
//          by the mass moves (M = plant.mass, total, masses included).
// Bench:   yaw — the bearing holds ω_x = ω_y = 0 (constraint torque), only the z equation is kept;
//          free — three-axis spherical bearing.
// With τ_ext = 0, R(q) H is conserved exactly by the model, mass moves included (checked in tests
// to 1e-8).
//
// Thread: configure/setters on the owning thread; derivative() is const, allocation-free and
// called by the control thread through the sim device.

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "core/rigs/picosat/gimbal_servo.h"
#include "core/rigs/picosat/pyramid_geometry.h"

namespace cmg::core::picosat {

enum class BenchMode : std::uint8_t { Yaw, Free };
enum class UnitState : std::uint8_t { Enabled, Locked, Failed };

struct PlantParams {
  Eigen::Vector3d inertia{2.0e-3, 2.0e-3, 1.8e-3};  ///< principal J, kg·m² [plant.Jxx Jyy Jzz]
  double mass = 0.96;                               ///< kg [plant.mass]
  double gravity = 9.81;                            ///< m/s² [plant.gravity]
  Eigen::Vector3d comOffset{0, 0, 0};  ///< centre of mass from the bearing centre, body, m
  double bearingDamping = 0.0;         ///< N·m·s/rad [plant.bearing_damping]
  double gimbalInertia = 2.0e-6;       ///< kg·m² [plant.gimbal_inertia]
  double rotorTimeConstant = 5.0;      ///< s [plant.rotor_time_constant]
  double brakeBandwidth = 100.0;       ///< 1/s [plant.brake_bandwidth]
  double beta = 0.9553166181245093;    ///< rad [cmg.beta_deg]
  double h = 2.0e-3;                   ///< N·m·s [cmg.h]
  BenchMode bench = BenchMode::Free;   ///< [bench.mode]
  // AMBS (ambs.*, ambs/ambs_geometry.h). ambsMass = 0: no moving masses.
  double ambsMass = 0.0;                                ///< m, each moving mass, kg [ambs.mass_kg]
  Eigen::Matrix3d ambsArms = Eigen::Matrix3d::Zero();   ///< columns d_j (unit arm directions)
  Eigen::Matrix3d ambsLever = Eigen::Matrix3d::Zero();  ///< columns p0_j × d_j, m
  Eigen::Matrix3d ambsNominal = Eigen::Matrix3d::Zero();  ///< columns p0_j (nominal points), m
  double ambsGain = 10.0;                                 ///< k, 1/s [ambs.servo_gain]
  double ambsMaxSpeed = 0.045;                            ///< m/s [ambs.max_speed]
  double ambsMaxAccel = 5.5;                              ///< m/s² [ambs.max_accel]
  std::array<UnitState, 4> units{UnitState::Enabled, UnitState::Enabled, UnitState::Enabled,
                                 UnitState::Enabled};
};

class PicosatPlant {
 public:
  static constexpr std::size_t kQ = 0, kW = 4, kDelta = 7, kRate = 11, kRotor = 15, kServo = 19;
  static constexpr std::size_t kAmbs = kServo + 4 * GimbalServo::kMaxInternalStates;  ///< s1..s3
  static constexpr std::size_t kAmbsRate = kAmbs + 3;  ///< ṡ1..ṡ3
  static constexpr std::size_t kStateSize = kAmbsRate + 3;
  using State = std::array<double, kStateSize>;

  /// Quantities derived in a derivative evaluation (body frame, SI).
  struct Outputs {
    Eigen::Vector3d omegaDot = Eigen::Vector3d::Zero();
    Vector4 deltaDDot = Vector4::Zero();
    Eigen::Vector3d clusterTorque = Eigen::Vector3d::Zero();     ///< torque of the cluster on J
    Eigen::Vector3d externalTorque = Eigen::Vector3d::Zero();    ///< gravity + damping
    Eigen::Vector3d constraintTorque = Eigen::Vector3d::Zero();  ///< bearing (yaw mode)
    Vector4 gimbalTorque = Vector4::Zero();                ///< drive torque about each g_i, N·m
    Eigen::Vector3d massTorque = Eigen::Vector3d::Zero();  ///< reaction of the AMBS masses, N·m
    Eigen::Vector3d comOffset = Eigen::Vector3d::Zero();   ///< r = r0 + mass shift, body, m
  };

  /// The part of a derivative evaluation that depends on the state and the parameters only
  /// (not on the gimbal commands, the mass targets or t): an integrator that evaluates the same
  /// state twice with different commands (the outputs at the end of a control period, then the
  /// first stage of the next) computes it once. Body frame, SI.
  struct StateTerms {
    Matrix34 hd, cd;              ///< rotor and torque directions ĥ_i(δ_i), ĉ_i(δ_i)
    Eigen::Matrix3d j, jdot;      ///< J(s), J̇(s, ṡ)
    Eigen::Vector3d hMass;        ///< momentum of the moving masses
    Eigen::Vector3d hTot;         ///< total angular momentum (body)
    Eigen::Vector3d tauExt;       ///< gravity + bearing damping
    Eigen::Vector3d com;          ///< centre-of-mass offset r
    Eigen::Vector3d hKnownState;  ///< Σ ḣ_r,i ĥ_i + Σ h_r,i δ̇_i ĉ_i + J̇ ω
    Eigen::Vector3d rhsState;     ///< τ_ext − ω × H − hKnownState
    Vector4 hdot;                 ///< rotor momentum rates
    Vector4 gyro;                 ///< h_r,i g_i·(ω × ĥ_i) (torque-driven gimbal rows)
  };

  PicosatPlant() = default;
  /// Sets parameters; `servo` must outlive the plant. Owning thread.
  void configure(const PlantParams& params, const GimbalServo* servo);
  const PlantParams& params() const { return params_; }
  PlantParams& mutableParams() { return params_; }  ///< live changes (control thread)
  const PyramidGeometry& geometry() const { return geometry_; }
  void setBeta(double beta) {
    params_.beta = beta;
    geometry_ = PyramidGeometry(beta);
  }

  /// Rest state: identity attitude, gimbals at `delta`, rotors at speed (failed: stopped).
  State restState(const Vector4& delta) const;

  void setCommand(const Vector4& rateCommand) noexcept { command_ = rateCommand; }
  const Vector4& command() const noexcept { return command_; }
  /// AMBS mass position targets (m along each arm from nominal), held. Control thread.
  void setMassTargets(const Eigen::Vector3d& targets) noexcept { massTargets_ = targets; }
  const Eigen::Vector3d& massTargets() const noexcept { return massTargets_; }

  /// dx/dt at time t. Never allocates; `outputs` optional.
  void derivative(const State& x, State& dxdt, double t, Outputs* outputs = nullptr) const noexcept;
  /// The same with the state terms of `x` computed beforehand by stateTerms(x, terms) (under
  /// the current parameters). Never allocates.
  void derivative(const State& x, const StateTerms& terms, State& dxdt, double t,
                  Outputs* outputs = nullptr) const noexcept;
  /// The command-independent terms of a derivative at `x`. Never allocates.
  void stateTerms(const State& x, StateTerms& terms) const noexcept;

  /// CMG momentum (rotors + gimbal relative spin), body frame, N·m·s.
  Eigen::Vector3d cmgMomentum(const State& x) const noexcept;
  /// Momentum of the AMBS masses moving along their arms, body frame, N·m·s.
  Eigen::Vector3d massMomentum(const State& x) const noexcept;
  /// Platform inertia J(s) about the bearing centre with the masses where they are, body, kg·m².
  Eigen::Matrix3d inertia(const State& x) const noexcept;
  /// Centre-of-mass offset from the bearing centre with the masses where they are, body, m.
  Eigen::Vector3d comOffset(const State& x) const noexcept;
  /// Total angular momentum about the bearing centre in the inertial frame, N·m·s.
  Eigen::Vector3d inertialMomentum(const State& x) const noexcept;
  /// The same from the state terms of `x` (stateTerms(x, terms)): no second sincos per gimbal.
  Eigen::Vector3d inertialMomentum(const State& x, const StateTerms& terms) const noexcept;
  /// Rotation body→inertial of the (normalised) quaternion in x.
  static Eigen::Matrix3d rotation(const State& x) noexcept;
  /// Renormalises the quaternion (after an integration step; R(q/|q|) is what the model uses,
  /// so this changes no physics).
  static void normalise(State& x) noexcept;

 private:
  PlantParams params_;
  PyramidGeometry geometry_;
  const GimbalServo* servo_ = nullptr;
  Vector4 command_ = Vector4::Zero();
  Eigen::Vector3d massTargets_ = Eigen::Vector3d::Zero();
};

}  // namespace cmg::core::picosat
