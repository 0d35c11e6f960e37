// SPDX-License-Identifier: MIT
// The picosat twin's own RK4 (issue 17: the first stage reuses the state terms of the outputs
// evaluation that ended the previous period) integrates exactly as Boost.Odeint's runge_kutta4
// on the plant did: the same state bit for bit after every control period, with the gimbal
// commands and the mass targets changing between periods, on the free and the yaw bench and
// with sub-steps; and a live parameter change between periods is seen by the next first stage.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "core/common/resource_paths.h"
#include "core/params/parameter_registry.h"
#include "core/rigs/picosat/picosat_sim_device.h"

namespace cmg::core::picosat {
namespace {

using State = PicosatPlant::State;

// The former advance(): odeint's runge_kutta4 over `n` sub-steps, the quaternion renormalised
// after each.
void referenceAdvance(const PicosatPlant& plant, State& x, double& t, double dt, int n) {
  boost::numeric::odeint::runge_kutta4<State> stepper;
  auto system = [&plant](const State& s, State& d, double tt) { plant.derivative(s, d, tt); };
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    stepper.do_step(system, x, t, h);
    t += h;
    PicosatPlant::normalise(x);
  }
}

void runAgainstReference(
    ParameterRegistry params, int periods,
    const std::function<void(PicosatSimDevice&, PicosatPlant&, int)>& between = {}) {
  const double dt = 1e-3;
  PicosatSimDevice dev;
  dev.configure(params, dt);
  dev.setInitial("wx", 0.02);
  dev.setInitial("wz", -0.03);
  dev.setInitial("delta2", 0.4);
  dev.activate();
  // The reference integrates a copy of the device's plant (same parameters and servo) from the
  // same start.
  PicosatPlant plant = dev.plant();
  double sensors[18];
  dev.read(0.0, sensors);
  State x = plant.restState(Vector4(sensors[7], sensors[8], sensors[9], sensors[10]));
  for (std::size_t i = 0; i < 7; ++i) x[i] = sensors[i];
  const int n =
      std::max(1, static_cast<int>(std::ceil(dt / params.value("plant.max_step") - 1e-9)));
  double t = 0.0;
  for (int k = 0; k < periods; ++k) {
    double act[7];
    for (int i = 0; i < 4; ++i) act[i] = 0.5 * std::sin(0.01 * k + i);
    for (int j = 0; j < 3; ++j) act[4 + j] = 0.02 * std::sin(0.003 * k + j);
    if (between) between(dev, plant, k);
    dev.write(t, act);
    plant.setCommand(Vector4(act[0], act[1], act[2], act[3]));
    plant.setMassTargets(Eigen::Vector3d(act[4], act[5], act[6]));
    dev.advance(dt);
    referenceAdvance(plant, x, t, dt, n);
    dev.read(t, sensors);
    const std::size_t stateOf[18] = {0,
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
    for (std::size_t i = 0; i < 18; ++i) {
      ASSERT_EQ(std::memcmp(&sensors[i], &x[stateOf[i]], sizeof(double)), 0)
          << "period " << k << ", sensor " << i << ": " << sensors[i] << " vs " << x[stateOf[i]];
    }
  }
}

TEST(PicosatDeviceRk4, FreeBenchMatchesOdeintBitForBit) {
  ParameterRegistry params = ParameterRegistry::fromRigFile(rigFilePath("picosat"));
  params.applyAssignment("bench.mode=free");
  runAgainstReference(params, 800);
}

TEST(PicosatDeviceRk4, YawBenchWithSubStepsMatchesOdeintBitForBit) {
  ParameterRegistry params = ParameterRegistry::fromRigFile(rigFilePath("picosat"));
  params.applyAssignment("bench.mode=yaw");
  params.applyAssignment("plant.max_step=0.0004");  // three sub-steps per period
  runAgainstReference(params, 400);
}

TEST(PicosatDeviceRk4, ALiveParameterChangeReachesTheNextFirstStage) {
  // The centre-of-mass offset (live) moved between two periods, in the twin (onParameter) and
  // in the reference plant: were the next first stage to reuse the state terms of the old
  // gravity torque, the bits would part.
  ParameterRegistry params = ParameterRegistry::fromRigFile(rigFilePath("picosat"));
  params.applyAssignment("bench.mode=free");
  const std::size_t com = params.indexOf("plant.com_offset_z");
  runAgainstReference(params, 300, [&](PicosatSimDevice& dev, PicosatPlant& plant, int k) {
    if (k != 150) return;
    dev.onParameter(com, -0.004);
    plant.mutableParams().comOffset.z() = -0.004;
  });
}

}  // namespace
}  // namespace cmg::core::picosat
