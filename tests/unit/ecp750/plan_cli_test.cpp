// SPDX-License-Identifier: MIT
// `cmglab plan` (app/cli/plan_command.h) as a user runs it: the real binary, its JSON on stdout
// compared with the in-process plan, and bad input refused with exit 2 and one message.
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/common/resource_paths.h"
#include "core/session/dry_run.h"
#include "core/session/ecp_loop_plan.h"

namespace cmg::core {
namespace {

struct Result {
  int status = -1;
  std::string out;
};

Result run(const std::string& args) {
  Result r;
  const std::string cmd = std::string(CMGLAB_BIN) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

TEST(PlanCli, TheEcpLoopTableIsTheInProcessPlan) {
  const Result r = run("plan --rig ecp750 --sequence multi-loop");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string file = presetDir("ecp750") + "/multi-loop.json";
  const EcpLoopPlan plan =
      planEcpLoops(applySequenceSettings("ecp750", file), file, PlanModel::Friction);
  EXPECT_EQ(j["model"], "friction");
  ASSERT_EQ(j["loops"].size(), plan.loops.size());
  for (std::size_t i = 0; i < plan.loops.size(); ++i) {
    EXPECT_DOUBLE_EQ(j["loops"][i]["a"].get<double>(), plan.loops[i].a);
    EXPECT_DOUBLE_EQ(j["loops"][i]["eta"].get<double>(), plan.loops[i].etaEnd);
  }
}

TEST(PlanCli, TheIdealModelAndASetChangeThePlan) {
  const Result ideal = run("plan --rig ecp750 --sequence multi-loop --model ideal");
  ASSERT_EQ(ideal.status, 0) << ideal.out;
  EXPECT_EQ(nlohmann::json::parse(ideal.out)["loops"].size(), 1u);
  const Result heavy =
      run("plan --rig ecp750 --sequence multi-loop --set plant.friction.axis4.coulomb=0.012");
  const Result shipped = run("plan --rig ecp750 --sequence multi-loop");
  ASSERT_EQ(heavy.status, 0) << heavy.out;
  EXPECT_GT(nlohmann::json::parse(heavy.out)["loops"].size(),
            nlohmann::json::parse(shipped.out)["loops"].size());
}

TEST(PlanCli, ThePicosatPathCarriesItsMargin) {
  const Result r = run("plan --rig picosat --sequence yaw-slew-30 --sample 0.5");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["path"].size(), 10u);
  EXPECT_GT(j["min_margin"].get<double>(), 0.0);
  EXPECT_EQ(j["path"][0]["H"].size(), 3u);
}

TEST(PlanCli, BadInputExitsTwoWithOneMessageNamingIt) {
  const Result model = run("plan --rig ecp750 --sequence multi-loop --model magic");
  EXPECT_EQ(model.status, 2) << model.out;
  EXPECT_NE(model.out.find("--model 'magic'"), std::string::npos) << model.out;
  const Result rig =
      run("plan --rig ecp750 --sequence " + presetDir("gyrobike") + "/recovery.json");
  EXPECT_EQ(rig.status, 2) << rig.out;
  EXPECT_NE(rig.out.find("recovery.json"), std::string::npos) << rig.out;
  const Result gyro = run("plan --rig gyrobike --sequence recovery");
  EXPECT_EQ(gyro.status, 2) << gyro.out;
  EXPECT_NE(gyro.out.find("no planning preview"), std::string::npos) << gyro.out;
}

}  // namespace
}  // namespace cmg::core
