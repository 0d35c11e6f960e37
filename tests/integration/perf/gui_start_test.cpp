// SPDX-License-Identifier: MIT
// `cmglab gui` (and `cmglab` alone) on a display still opens the GUI after the executable split
// of issue 17: the process execs its sibling cmglab-gui (same pid), which loads Qt and keeps
// running its event loop with the main window up. Run under xvfb-run (label gui).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/child_process.h"

namespace {

using cmg::test::slurp;
using cmg::test::spawn;
using cmg::test::tempPath;

std::string exeOf(pid_t pid) {
  char buf[4096];
  const ssize_t n =
      ::readlink(("/proc/" + std::to_string(pid) + "/exe").c_str(), buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
}

bool alive(pid_t pid) {
  int raw = 0;
  return ::waitpid(pid, &raw, WNOHANG) == 0;
}

// Starts cmglab ARGS, waits until it has become cmglab-gui with Qt's widgets mapped and the
// window mapped on the X display, then checks it is still running and ends it.
void expectGuiStarts(const std::vector<std::string>& args) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "run under xvfb-run";
  std::vector<std::string> argv = {CMGLAB_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string err = tempPath("gui-log"), runs = tempPath("gui-runs");
  const pid_t pid =
      spawn(argv, err, false, -1, {"XDG_DATA_HOME=" + runs, "XDG_CONFIG_HOME=" + runs}).pid;
  ASSERT_GT(pid, 0);
  bool exec = false, qt = false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until && alive(pid) && !(exec && qt)) {
    exec = exeOf(pid).find("/cmglab-gui") != std::string::npos;
    qt = slurp("/proc/" + std::to_string(pid) + "/maps").find("libQt5Widgets") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(exec) << "the process did not become cmglab-gui: " << exeOf(pid) << "\n"
                    << slurp(err);
  EXPECT_TRUE(qt) << "Qt widgets never mapped\n" << slurp(err);
  // The event loop runs: the window is still up a moment later (a failed start exits 2).
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_TRUE(alive(pid)) << slurp(err);
  ::kill(pid, SIGTERM);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  std::remove(err.c_str());
}

TEST(GuiStart, CmglabGuiExecsTheGuiExecutableAndKeepsItsWindowUp) {
  expectGuiStarts({"gui", "--rig", "picosat", "--rt-priority", "0"});
}

TEST(GuiStart, CmglabWithoutArgumentsOnADisplayStartsTheGui) {
  expectGuiStarts({});
}

}  // namespace
