// SPDX-License-Identifier: MIT
#pragma once
// Child processes for the tests that drive the real binaries (`cmglab`, `cmglab-rig`, the
// reference-firmware test device): start one with its output in a log file (stdout optionally
// piped back), read its stdout until a line appears, wait for it with a deadline (SIGKILL
// after), run one to its end with its output and resource usage (exit status, peak RSS), and
// read a file whole. Every wait is bounded, so a hung child fails a test instead of hanging
// CTest.
//
// Thread: the test's. POSIX only.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cmg::test {

/// An environment variable's value, "" when unset.
inline std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

/// In a forked child: adds `extraEnv` ("K=V") to the environment and execs `args` (argv[0] a
/// path); exit 127 when exec fails. Never returns.
[[noreturn]] inline void execInChild(const std::vector<std::string>& args,
                                     const std::vector<std::string>& extraEnv) {
  for (const auto& kv : extraEnv) ::putenv(const_cast<char*>(kv.c_str()));
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  ::_exit(127);
}

struct Child {
  pid_t pid = -1;
  int out = -1;  ///< read end of its stdout when piped, else -1
};

/// Starts `args` (argv[0] a path) with stderr — and stdout unless `pipeStdout` — into `logFile`
/// (created 0666 so a child running as another user can write it). `uid` >= 0: the child drops
/// to that uid and gid first (root tests only; exit 126 when it cannot). `extraEnv` ("K=V") is
/// added to the child's environment. Exit 127: exec failed.
inline Child spawn(const std::vector<std::string>& args, const std::string& logFile,
                   bool pipeStdout, int uid = -1, const std::vector<std::string>& extraEnv = {}) {
  int fds[2] = {-1, -1};
  if (pipeStdout && ::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int log = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    ::dup2(log, 2);
    ::dup2(pipeStdout ? fds[1] : log, 1);
    if (pipeStdout) ::close(fds[0]);
    if (uid >= 0) {
      if (::setgid(static_cast<gid_t>(uid)) != 0 || ::setuid(static_cast<uid_t>(uid)) != 0)
        ::_exit(126);
    }
    execInChild(args, extraEnv);
  }
  if (pipeStdout) ::close(fds[1]);
  return {pid, pipeStdout ? fds[0] : -1};
}

/// Reads `fd` until `needle` is in the text (which starts as `text`), EOF, or `timeout_s`.
inline std::string readUntil(int fd, const std::string& needle, double timeout_s,
                             std::string text = "") {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  char buf[4096];
  while (text.find(needle) == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

/// Waits for `pid` to exit up to `timeout_s`, then SIGKILLs it; its exit status, or -1 (killed
/// by a signal or by the deadline).
inline int waitFor(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

/// The whole file ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A path under the test's temporary directory, unique to this process.
inline std::string tempPath(const std::string& stem) {
  return std::string(::testing::TempDir()) + "cmglab-" + std::to_string(::getpid()) + "-" + stem;
}

struct ChildResult {
  int status = -1;     ///< exit status, -1 when killed by a signal or by the deadline
  std::string out;     ///< stdout
  std::string err;     ///< stderr
  long maxRssKiB = 0;  ///< peak resident set size of the child (wait4)
};

/// Runs `args` (argv[0] an absolute path) with `extraEnv` ("K=V") added to the environment, its
/// stdout and stderr into temporary files unique to this process, to its end or `timeout_s`
/// (SIGKILL after); its exit status, output and peak RSS.
inline ChildResult runChild(const std::vector<std::string>& args,
                            const std::vector<std::string>& extraEnv = {},
                            double timeout_s = 120.0) {
  static int serial = 0;
  const std::string stem = tempPath("child-" + std::to_string(serial++));
  const std::string outPath = stem + ".out", errPath = stem + ".err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(outPath.c_str(), "w", stdout) || !std::freopen(errPath.c_str(), "w", stderr))
      ::_exit(126);
    execInChild(args, extraEnv);
  }
  ChildResult r;
  if (pid > 0) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
    int raw = 0;
    rusage ru{};
    pid_t got = 0;
    while ((got = ::wait4(pid, &raw, WNOHANG, &ru)) == 0 &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (got == 0) {
      ::kill(pid, SIGKILL);
      ::wait4(pid, &raw, 0, &ru);
    } else if (got == pid) {
      r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    }
    r.maxRssKiB = ru.ru_maxrss;
  }
  r.out = slurp(outPath);
  r.err = slurp(errPath);
  std::remove(outPath.c_str());
  std::remove(errPath.c_str());
  return r;
}

}  // namespace cmg::test
