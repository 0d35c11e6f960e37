// SPDX-License-Identifier: MIT
// Start-up of the headless commands (issue 17): `cmglab` links no Qt (the GUI is the separate
// executable cmglab-gui) and loads no HDF5 / matio unless a MAT file is written. Checked through
// the real binary with the dynamic loader's own report (LD_DEBUG=libs, written to a file by
// LD_DEBUG_OUTPUT): every object the loader initialises is listed, whether linked or dlopen'ed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/child_process.h"

namespace {

using cmg::test::runChild;
using cmg::test::slurp;
using cmg::test::tempPath;

struct Loaded {
  int status = -1;
  std::string objects;  // one "calling init: PATH" line per object the loader initialised
  std::string err;
};

// Runs cmglab ARGS and returns what the loader initialised (every LD_DEBUG file of the run).
Loaded loadedBy(const std::vector<std::string>& args, std::vector<std::string> env = {}) {
  const std::string dir = tempPath("ld-debug");
  std::filesystem::create_directories(dir);
  std::vector<std::string> argv = {CMGLAB_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  env.push_back("LD_DEBUG=libs");
  env.push_back("LD_DEBUG_OUTPUT=" + dir + "/ld");
  const auto r = runChild(argv, env);
  Loaded out;
  out.status = r.status;
  out.err = r.err;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    std::istringstream lines(slurp(f.path().string()));
    for (std::string line; std::getline(lines, line);) {
      if (line.find("calling init:") != std::string::npos) out.objects += line + "\n";
    }
  }
  std::filesystem::remove_all(dir);
  return out;
}

struct HeadlessCase {
  const char* name;
  std::vector<std::string> args;
};

std::vector<HeadlessCase> headlessCases() {
  const std::string res = std::string(CMGLAB_SOURCE_DIR) + "/resources";
  return {
      {"version", {"--version"}},
      {"run_of_zero_length", {"run", "--rig", "ecp750", "--duration", "0"}},
      {"picosat_run", {"run", "--rig", "picosat", "--duration", "0.01", "--summary", "/dev/null"}},
      {"params", {"params", "--rig", "picosat", "--json"}},
      {"runs_list", {"runs", "list", "--runs-dir", tempPath("no-runs")}},
      {"help", {"--help"}},
  };
}

void PrintTo(const HeadlessCase& c, std::ostream* os) {
  *os << "cmglab";
  for (const auto& a : c.args) *os << " " << a;
}

class HeadlessStartup : public ::testing::TestWithParam<HeadlessCase> {};

TEST_P(HeadlessStartup, LoadsNoQt) {
  const Loaded l = loadedBy(GetParam().args, {"DISPLAY=", "QT_QPA_PLATFORM="});
  // The loader did report (libc is always initialised): the check below is not vacuous.
  ASSERT_NE(l.objects.find("libc.so"), std::string::npos) << "no LD_DEBUG output\n" << l.err;
  EXPECT_EQ(l.objects.find("libQt5"), std::string::npos) << l.objects;
}

TEST_P(HeadlessStartup, LoadsNeitherHdf5NorMatio) {
#ifdef CMGLAB_CORE_LINKS_MATIO
  GTEST_SKIP() << "cmg_core still links libmatio (the MAT exporter is not a loadable module in "
                  "this tree)";
#else
  const Loaded l = loadedBy(GetParam().args, {"DISPLAY=", "QT_QPA_PLATFORM="});
  ASSERT_NE(l.objects.find("libc.so"), std::string::npos) << "no LD_DEBUG output\n" << l.err;
  EXPECT_EQ(l.objects.find("libhdf5"), std::string::npos) << l.objects;
  EXPECT_EQ(l.objects.find("libmatio"), std::string::npos) << l.objects;
#endif
}

INSTANTIATE_TEST_SUITE_P(Cmglab, HeadlessStartup, ::testing::ValuesIn(headlessCases()),
                         [](const ::testing::TestParamInfo<HeadlessCase>& info) {
                           return std::string(info.param.name);
                         });

// Without a display, `cmglab` alone and `cmglab gui` still answer with the pointer to
// `cmglab run` (exit 2), before anything of the GUI is loaded.
TEST(GuiFrontEnd, WithoutADisplayPointsToRunAndLoadsNoQt) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{}, std::vector<std::string>{"gui", "--rig", "picosat"}}) {
    const Loaded l = loadedBy(args, {"DISPLAY=", "WAYLAND_DISPLAY=", "QT_QPA_PLATFORM="});
    EXPECT_EQ(l.status, 2);
    EXPECT_NE(l.err.find("cmglab run"), std::string::npos) << l.err;
    EXPECT_EQ(l.objects.find("libQt5"), std::string::npos) << l.objects;
  }
}

// A bad GUI option is refused by the front end itself (exit 2, the option named).
TEST(GuiFrontEnd, RefusesABadGuiOptionWithoutStartingTheGui) {
  const Loaded l = loadedBy({"gui", "--rt-priority", "500"}, {"DISPLAY=:99"});
  EXPECT_EQ(l.status, 2);
  EXPECT_NE(l.err.find("--rt-priority"), std::string::npos) << l.err;
  EXPECT_EQ(l.objects.find("libQt5"), std::string::npos) << l.objects;
}

}  // namespace
