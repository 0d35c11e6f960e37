// SPDX-License-Identifier: MIT
#pragma once
// SimDeviceBase: the Device plumbing every rig's simulated twin shares, so that each twin
// (ecp750, gyrobike, picosat) states only its own physics: plant, integrator, sensor and
// actuator models, parameters, initial state and published signals.
//
// What it provides:
//  - url() "sim" and isSimulated() true (the `--device sim` choice);
//  - deactivate() that does nothing: a twin has no link to close;
//  - health(): a link that is always up, with zero errors and latency, whose `framesReceived`
//    counts ticks (read() calls): the twin has no frames, a tick stands in for one (see
//    DeviceHealth). The twin decides where the count restarts (resetTicks());
//  - indexOfName(): where a signal name stands in a twin's fixed name table (setInitial by name).
//
// OdeSimDevice<State> adds what the twins whose plant is an ODE over a fixed-size state share:
// the state and its initial value, simulated time, the accessors tests read them by, and the
// integration of one control period in equal sub-steps of Boost.Odeint's classic runge_kutta4
// (substepsOf, integrate). Each twin still chooses its sub-step count and its right-hand side.
//
// Thread: as Device (core/rig/device.h). countTick() and health() run on the control thread
// (noexcept, no allocation); resetTicks() runs in a lifecycle call on the owning thread, before
// the control thread starts. integrate() runs on the control thread from advance(): no
// allocation (State is a std::array, so the stepper's buffers are fixed-size members).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "core/rig/device.h"

namespace cmg::core {

class SimDeviceBase : public Device {
 public:
  std::string url() const override { return "sim"; }
  bool isSimulated() const override { return true; }
  /// Nothing to close. Never throws.
  void deactivate() noexcept override {}
  /// Link up, no errors; framesReceived = ticks counted since the last resetTicks().
  DeviceHealth health() const noexcept override {
    DeviceHealth h;
    h.framesReceived = ticks_;
    return h;
  }

 protected:
  SimDeviceBase() = default;

  /// Control thread, from read(): one more tick for health().framesReceived.
  void countTick() noexcept { ++ticks_; }
  /// Lifecycle (configure or activate, as the twin documents): the tick count restarts at 0.
  void resetTicks() noexcept { ticks_ = 0; }

  /// Index of `name` in `names` (exact, case-sensitive match), or nullopt when it is not there.
  /// Pure; never allocates.
  template <std::size_t N>
  static std::optional<std::size_t> indexOfName(const char* const (&names)[N],
                                                std::string_view name) noexcept {
    for (std::size_t i = 0; i < N; ++i) {
      if (name == names[i]) return i;
    }
    return std::nullopt;
  }

 private:
  std::uint64_t ticks_ = 0;
};

/// Declares, in a twin's class, the Device calls every twin implements itself (their contract is
/// Device's, core/rig/device.h; what a twin's versions do, which names setInitial accepts and
/// what they throw, its header says above this line):
///   configure, setInitial, activate (owner thread); read, write, advance, onParameter,
///   syncToMeasurement (control thread, noexcept); describeSignals, fillSignals (its extra
///   signals).
/// Use: `CMGLAB_SIM_DEVICE_OVERRIDES;` in the public section.
#define CMGLAB_SIM_DEVICE_OVERRIDES                                                 \
  void configure(const ParameterRegistry& params, double controlPeriod_s) override; \
  void setInitial(std::string_view signal, double value) override;                  \
  void activate() override;                                                         \
  ReadStatus read(double t, double* sensors) noexcept override;                     \
  void write(double t, const double* actuators) noexcept override;                  \
  void advance(double dt) noexcept override;                                        \
  void onParameter(std::size_t index, double value) noexcept override;              \
  bool syncToMeasurement(const double* sensors) noexcept override;                  \
  void describeSignals(SignalLayout& layout) const override;                        \
  void fillSignals(double* out) const noexcept override

/// A twin whose plant is the ODE dx/dt = f(x, t) over `State` (a std::array of doubles).
template <class State>
class OdeSimDevice : public SimDeviceBase {
 public:
  /// Exact plant state (tests, benchmarks).
  const State& state() const noexcept { return x_; }
  /// Simulated time since activate() (which resets t_), s.
  double time() const noexcept { return t_; }

 protected:
  OdeSimDevice() = default;

  /// The least number of equal sub-steps of at most `maxStep_s` that make up `dt` (at least 1;
  /// a ratio within 1e-9 of a whole number counts as that number).
  static int substepsOf(double dt, double maxStep_s) noexcept {
    return std::max(1, static_cast<int>(std::ceil(dt / maxStep_s - 1e-9)));
  }

  /// Integrates x_ over `dt` in `n` equal runge_kutta4 steps of `system(x, dxdt, t)`, advancing
  /// t_ by each step, and calls `afterStep(x_)` after each (e.g. to renormalise a quaternion).
  template <class System, class AfterStep>
  void integrate(System&& system, double dt, int n, AfterStep&& afterStep) noexcept {
    const double h = dt / n;
    for (int k = 0; k < n; ++k) {
      stepper_.do_step(system, x_, t_, h);
      t_ += h;
      afterStep(x_);
    }
  }
  template <class System>
  void integrate(System&& system, double dt, int n) noexcept {
    integrate(system, dt, n, [](State&) noexcept {});
  }

  /// As integrate(), with the first stage of each step given by `firstStage(x, dxdt, t)`: the
  /// same derivative as `system`'s at x, evaluated the caller's cheaper way (e.g. from terms it
  /// kept of x). odeint's do_step overload that takes dxdt at x, so the arithmetic is the
  /// stepper's own.
  template <class System, class FirstStage, class AfterStep>
  void integrateFromFirstStage(System&& system, FirstStage&& firstStage, double dt, int n,
                               AfterStep&& afterStep) noexcept {
    const double h = dt / n;
    for (int k = 0; k < n; ++k) {
      firstStage(x_, dxdt_, t_);
      stepper_.do_step(system, x_, dxdt_, t_, h);
      t_ += h;
      afterStep(x_);
    }
  }

  State initial_{};  ///< where activate() starts the plant (setInitial fills it)
  State x_{};        ///< plant state
  double t_ = 0.0;   ///< simulated time, s

 private:
  boost::numeric::odeint::runge_kutta4<State> stepper_;
  State dxdt_{};  // integrateFromFirstStage's first stage
};

}  // namespace cmg::core
