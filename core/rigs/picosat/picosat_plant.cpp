// SPDX-License-Identifier: MIT
#include "core/rigs/picosat/picosat_plant.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>  // Matrix3d::inverse()

#include "core/rigs/picosat/attitude_math.h"

namespace cmg::core::picosat {

void PicosatPlant::configure(const PlantParams& params, const GimbalServo* servo) {
  params_ = params;
  geometry_ = PyramidGeometry(params.beta);
  servo_ = servo;
}

PicosatPlant::State PicosatPlant::restState(const Vector4& delta) const {
  State x{};
  x[kQ] = 1.0;
  for (std::size_t i = 0; i < 4; ++i) {
    x[kDelta + i] = delta[static_cast<int>(i)];
    x[kRotor + i] = params_.units[i] == UnitState::Failed ? 0.0 : params_.h;
    if (servo_)
      servo_->initialInternal(i, x[kDelta + i], &x[kServo + i * GimbalServo::kMaxInternalStates]);
  }
  return x;
}

Eigen::Matrix3d PicosatPlant::rotation(const State& x) noexcept {
  return Eigen::Quaterniond(x[0], x[1], x[2], x[3]).normalized().toRotationMatrix();
}

void PicosatPlant::normalise(State& x) noexcept {
  const double n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
  if (n > 0.0) {
    for (std::size_t i = 0; i < 4; ++i) x[i] /= n;
  }
}

Eigen::Vector3d PicosatPlant::cmgMomentum(const State& x) const noexcept {
  const Vector4 delta(x[kDelta], x[kDelta + 1], x[kDelta + 2], x[kDelta + 3]);
  const Vector4 rate(x[kRate], x[kRate + 1], x[kRate + 2], x[kRate + 3]);
  const Vector4 hr(x[kRotor], x[kRotor + 1], x[kRotor + 2], x[kRotor + 3]);
  return geometry_.rotorDirections(delta) * hr +
         params_.gimbalInertia * (geometry_.gimbalAxes() * rate);
}

Eigen::Vector3d PicosatPlant::massMomentum(const State& x) const noexcept {
  const Eigen::Vector3d sdot(x[kAmbsRate], x[kAmbsRate + 1], x[kAmbsRate + 2]);
  return params_.ambsMass * (params_.ambsLever * sdot);
}

Eigen::Vector3d PicosatPlant::comOffset(const State& x) const noexcept {
  const Eigen::Vector3d s(x[kAmbs], x[kAmbs + 1], x[kAmbs + 2]);
  return params_.comOffset + (params_.ambsMass / params_.mass) * (params_.ambsArms * s);
}

namespace {

// J(s) and J̇(s, ṡ) (header), the six entries of each symmetric matrix written out: each is the
// expression the 3×3 matrix form evaluates, m (a δ_rc − (p_r p_c − p0_r p0_c)) with
// a = |p|² − |p0|² (an off-diagonal m (0 − y) is m·(−y) exactly), accumulated arm by arm in the
// same order — the same bits at a third of the instructions.
void inertiaAndRate(const PlantParams& p, const double* s, const double* sd, Eigen::Matrix3d& j,
                    Eigen::Matrix3d* jdot) noexcept {
  j = p.inertia.asDiagonal();
  if (jdot) jdot->setZero();
  const double m = p.ambsMass;
  if (m == 0.0) return;
  // Masses resting at their nominal points (every preset but the AMBS ones): each term below is
  // an exact zero (p = p0, a = 0, ṡ = 0), so J = J0 and J̇ = 0 bit for bit.
  if (s[0] == 0.0 && s[1] == 0.0 && s[2] == 0.0 && sd[0] == 0.0 && sd[1] == 0.0 && sd[2] == 0.0)
    return;
  double j00 = j(0, 0), j11 = j(1, 1), j22 = j(2, 2), j01 = 0.0, j02 = 0.0, j12 = 0.0;
  double r00 = 0.0, r11 = 0.0, r22 = 0.0, r01 = 0.0, r02 = 0.0, r12 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double q0 = p.ambsNominal(0, k), q1 = p.ambsNominal(1, k), q2 = p.ambsNominal(2, k);
    const double d0 = p.ambsArms(0, k), d1 = p.ambsArms(1, k), d2 = p.ambsArms(2, k);
    const double x0 = q0 + s[k] * d0, x1 = q1 + s[k] * d1, x2 = q2 + s[k] * d2;
    const double a = (x0 * x0 + x1 * x1 + x2 * x2) - (q0 * q0 + q1 * q1 + q2 * q2);
    j00 += m * (a - (x0 * x0 - q0 * q0));
    j11 += m * (a - (x1 * x1 - q1 * q1));
    j22 += m * (a - (x2 * x2 - q2 * q2));
    j01 += m * -(x0 * x1 - q0 * q1);
    j02 += m * -(x0 * x2 - q0 * q2);
    j12 += m * -(x1 * x2 - q1 * q2);
    const double msd = m * sd[k];
    const double twoPd = 2.0 * (x0 * d0 + x1 * d1 + x2 * d2);
    r00 += msd * (twoPd - (d0 * x0 + x0 * d0));
    r11 += msd * (twoPd - (d1 * x1 + x1 * d1));
    r22 += msd * (twoPd - (d2 * x2 + x2 * d2));
    r01 += msd * -(d0 * x1 + x0 * d1);
    r02 += msd * -(d0 * x2 + x0 * d2);
    r12 += msd * -(d1 * x2 + x1 * d2);
  }
  j << j00, j01, j02, j01, j11, j12, j02, j12, j22;
  if (jdot) *jdot << r00, r01, r02, r01, r11, r12, r02, r12, r22;
}

}  // namespace

Eigen::Matrix3d PicosatPlant::inertia(const State& x) const noexcept {
  Eigen::Matrix3d j;
  inertiaAndRate(params_, &x[kAmbs], &x[kAmbsRate], j, nullptr);
  return j;
}

Eigen::Vector3d PicosatPlant::inertialMomentum(const State& x) const noexcept {
  const Eigen::Vector3d w(x[kW], x[kW + 1], x[kW + 2]);
  return rotation(x) * (inertia(x) * w + cmgMomentum(x) + massMomentum(x));
}

Eigen::Vector3d PicosatPlant::inertialMomentum(const State& x, const StateTerms& k) const noexcept {
  const Eigen::Vector3d w(x[kW], x[kW + 1], x[kW + 2]);
  const Vector4 rate(x[kRate], x[kRate + 1], x[kRate + 2], x[kRate + 3]);
  const Vector4 hr(x[kRotor], x[kRotor + 1], x[kRotor + 2], x[kRotor + 3]);
  const Eigen::Vector3d cmg = k.hd * hr + params_.gimbalInertia * (geometry_.gimbalAxes() * rate);
  return rotation(x) * (k.j * w + cmg + k.hMass);
}

void PicosatPlant::stateTerms(const State& x, StateTerms& k) const noexcept {
  const PlantParams& p = params_;
  const Eigen::Vector3d w(x[kW], x[kW + 1], x[kW + 2]);
  const Vector4 delta(x[kDelta], x[kDelta + 1], x[kDelta + 2], x[kDelta + 3]);
  const Vector4 rate(x[kRate], x[kRate + 1], x[kRate + 2], x[kRate + 3]);
  const Vector4 hr(x[kRotor], x[kRotor + 1], x[kRotor + 2], x[kRotor + 3]);
  geometry_.directions(delta, k.hd, k.cd);
  const Matrix34& g = geometry_.gimbalAxes();
  for (int i = 0; i < 4; ++i) {
    const double target = p.units[static_cast<std::size_t>(i)] == UnitState::Failed ? 0.0 : p.h;
    k.hdot[i] = (target - hr[i]) / p.rotorTimeConstant;
  }
  // Inertia with the masses where they are, and its rate (the masses slide along straight arms).
  inertiaAndRate(p, &x[kAmbs], &x[kAmbsRate], k.j, &k.jdot);
  k.hMass = massMomentum(x);
  k.hTot = k.j * w + p.gimbalInertia * (g * rate) + k.hd * hr + k.hMass;
  k.tauExt = -p.bearingDamping * w;
  k.com = comOffset(x);
  if (p.bench == BenchMode::Free) {
    // R(q)ᵀ (0, 0, −g): only the third row of R is needed.
    const Eigen::Quaterniond q = Eigen::Quaterniond(x[0], x[1], x[2], x[3]).normalized();
    const double tx = 2.0 * q.x(), ty = 2.0 * q.y(), tz = 2.0 * q.z();
    const Eigen::Vector3d r3(tz * q.x() - ty * q.w(), tz * q.y() + tx * q.w(),
                             1.0 - (tx * q.x() + ty * q.y()));
    k.tauExt += k.com.cross(p.mass * (-p.gravity * r3));
  }
  // Momentum rates of the rotors and the platform that do not depend on the unknown
  // accelerations nor on the mass servos' targets.
  k.hKnownState = k.hd * k.hdot + k.cd * hr.cwiseProduct(rate) + k.jdot * w;
  k.rhsState = k.tauExt - w.cross(k.hTot) - k.hKnownState;
  for (int i = 0; i < 4; ++i) k.gyro[i] = hr[i] * g.col(i).dot(w.cross(k.hd.col(i)));
}

void PicosatPlant::derivative(const State& x, State& dxdt, double t,
                              Outputs* outputs) const noexcept {
  StateTerms k;
  stateTerms(x, k);
  derivative(x, k, dxdt, t, outputs);
}

void PicosatPlant::derivative(const State& x, const StateTerms& k, State& dxdt, double t,
                              Outputs* outputs) const noexcept {
  const PlantParams& p = params_;
  const Eigen::Vector3d w(x[kW], x[kW + 1], x[kW + 2]);
  const Matrix34& g = geometry_.gimbalAxes();

  dxdt.fill(0.0);
  // Gimbal drives: a prescribed acceleration or a torque per unit.
  GimbalDrive drives[4];
  for (std::size_t i = 0; i < 4; ++i) {
    const double rate = x[kRate + i];
    if (p.units[i] != UnitState::Enabled || servo_ == nullptr) {
      drives[i].kind = GimbalDrive::Kind::Acceleration;
      drives[i].value = -p.brakeBandwidth * rate;
      continue;
    }
    GimbalServoState s;
    s.t = t;
    s.rateCommand = command_[static_cast<int>(i)];
    s.angle = x[kDelta + i];
    s.rate = rate;
    s.internal = &x[kServo + i * GimbalServo::kMaxInternalStates];
    drives[i] = servo_->drive(i, s, &dxdt[kServo + i * GimbalServo::kMaxInternalStates]);
  }

  // AMBS masses: each on its linear motor's position servo (cascade with speed and acceleration
  // limits); the acceleration does not depend on the body's, so it is known here.
  Eigen::Vector3d sddot = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) {
    const double s = x[kAmbs + static_cast<std::size_t>(j)];
    const double sd = x[kAmbsRate + static_cast<std::size_t>(j)];
    const double vRef =
        std::clamp(p.ambsGain * (massTargets_[j] - s), -p.ambsMaxSpeed, p.ambsMaxSpeed);
    sddot[j] = std::clamp(4.0 * p.ambsGain * (vRef - sd), -p.ambsMaxAccel, p.ambsMaxAccel);
    dxdt[kAmbs + static_cast<std::size_t>(j)] = sd;
    dxdt[kAmbsRate + static_cast<std::size_t>(j)] = sddot[j];
  }
  const Eigen::Vector3d hMassDot = p.ambsMass * (p.ambsLever * sddot);
  const Eigen::Vector3d rhsBody = k.rhsState - hMassDot;

  // Unknowns [ω̇; δ̈], coupled through
  //   body:    J ω̇ + I_g Σ g_i δ̈_i = rhsBody
  //   unit i:  δ̈_i = v_i (prescribed acceleration), or I_g (g_i·ω̇ + δ̈_i) = T_i − h_r,i g_i·(ω ×
  //   ĥ_i)
  // Block elimination instead of a general 7×7 LU (the LU was a third of a derivative): each
  // torque-driven unit gives δ̈_i = c_i − g_i·ω̇ with c_i = rhs_i / I_g, which turns the body
  // equation into the 3×3 system (J − I_g Σ_torque g_i g_iᵀ) ω̇ = rhsBody − I_g Σ_accel g_i v_i
  // − I_g Σ_torque g_i c_i. The reduced matrix is the platform inertia seen with the torque-driven
  // gimbals free to counter-rotate: symmetric positive definite, so a closed-form 3×3 solve is
  // well conditioned.
  const double ig = p.gimbalInertia;
  Eigen::Matrix3d mBody = k.j;
  Eigen::Vector3d rhsReduced = rhsBody;
  Vector4 c, coupled;  // δ̈_i = c_i − coupled_i (g_i·ω̇)
  for (int i = 0; i < 4; ++i) {
    const GimbalDrive& d = drives[i];
    const Eigen::Vector3d gi = g.col(i);
    if (d.kind == GimbalDrive::Kind::Acceleration) {
      c[i] = d.value;
      coupled[i] = 0.0;
    } else {
      c[i] = (d.value - k.gyro[i]) / ig;
      coupled[i] = 1.0;
      mBody.noalias() -= ig * (gi * gi.transpose());
    }
    rhsReduced -= (ig * c[i]) * gi;
  }
  Eigen::Vector3d wdot;
  if (p.bench == BenchMode::Yaw) {
    // The bearing supplies whatever x/y torque keeps ω_x = ω_y = 0: only the z row is kept.
    wdot = Eigen::Vector3d(0.0, 0.0, rhsReduced[2] / mBody(2, 2));
  } else {
    wdot = mBody.inverse() * rhsReduced;  // fixed-size 3×3: cofactors, no pivoting loop
  }
  Vector4 ddd;
  for (int i = 0; i < 4; ++i) ddd[i] = c[i] - coupled[i] * g.col(i).dot(wdot);

  quaternionRate(x.data(), w, &dxdt[kQ]);
  for (int i = 0; i < 3; ++i) dxdt[kW + static_cast<std::size_t>(i)] = wdot[i];
  for (std::size_t i = 0; i < 4; ++i) {
    dxdt[kDelta + i] = x[kRate + i];
    dxdt[kRate + i] = ddd[static_cast<int>(i)];
    dxdt[kRotor + i] = k.hdot[static_cast<int>(i)];
    if (p.units[i] != UnitState::Enabled) {
      for (std::size_t n = 0; n < GimbalServo::kMaxInternalStates; ++n) {
        dxdt[kServo + i * GimbalServo::kMaxInternalStates + n] = 0.0;
      }
    }
  }

  if (outputs) {
    const Vector4 rate(x[kRate], x[kRate + 1], x[kRate + 2], x[kRate + 3]);
    const Vector4 hr(x[kRotor], x[kRotor + 1], x[kRotor + 2], x[kRotor + 3]);
    outputs->omegaDot = wdot;
    outputs->deltaDDot = ddd;
    outputs->externalTorque = k.tauExt;
    // Cluster torque on the rigid platform: what is left of J ω̇ + ω × Jω after τ_ext (and, in
    // yaw mode, after the bearing's constraint torque).
    const Eigen::Vector3d hCmg = p.gimbalInertia * (g * rate) + k.hd * hr;
    const Eigen::Vector3d hCmgDot = p.gimbalInertia * (g * ddd) + (k.hKnownState - k.jdot * w);
    outputs->clusterTorque = -hCmgDot - w.cross(hCmg);
    outputs->massTorque = -hMassDot - w.cross(k.hMass);
    outputs->comOffset = k.com;
    outputs->constraintTorque = k.j * wdot + k.jdot * w + w.cross(k.j * w) - k.tauExt -
                                outputs->clusterTorque - outputs->massTorque;
    for (int i = 0; i < 4; ++i) {
      outputs->gimbalTorque[i] = p.gimbalInertia * (ddd[i] + g.col(i).dot(wdot)) + k.gyro[i];
    }
  }
}

}  // namespace cmg::core::picosat
