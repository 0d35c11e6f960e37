// SPDX-License-Identifier: MIT
// Hostile files and absurd sizes through the real `cmglab` binary: every one ends in exit 2 with
// a line naming the file and the limit, at once — never a crash, a hang or gigabytes of memory.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/sanitizer.h"

namespace {

struct Result {
  int status = -1;
  std::string output;    // stdout + stderr
  double seconds = 0.0;  // wall time of the child
  long maxRssKiB = 0;    // peak resident memory of the child
};

// Runs the binary through /bin/sh with the output captured; the child's peak RSS comes from
// wait4's rusage, so it is the binary's own (not a sum over earlier children).
Result run(const std::string& args, const std::string& envPrefix = "") {
  // Per process: ctest runs the tests of this binary side by side.
  const std::string out =
      ::testing::TempDir() + "hardening-output-" + std::to_string(::getpid()) + ".txt";
  const std::string cmd =
      envPrefix + "exec " + std::string(CMGLAB_BINARY) + " " + args + " > " + out + " 2>&1";
  Result r;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int raw = 0;
  struct rusage usage {};
  wait4(pid, &raw, 0, &usage);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.maxRssKiB = usage.ru_maxrss;
  std::ifstream in(out);
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string deepObjects(int depth) {
  std::string s;
  s.reserve(static_cast<std::size_t>(depth) * 6 + 2);
  for (int i = 0; i < depth; ++i) s += "{\"a\":";
  s += "1";
  s += std::string(static_cast<std::size_t>(depth), '}');
  return s;
}

TEST(HardeningCli, ASequenceNestedAHundredThousandDeepExitsTwoAtOnce) {
  const std::string path = write("deep-seq.json", std::string(100000, '['));
  const Result r = run("run --rig ecp750 --sequence " + path);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path + ":1:65: nested deeper than 64 levels"), std::string::npos)
      << r.output;
  EXPECT_LT(r.seconds, 10.0);  // today: a segfault after 15-75 s; this only separates the two
}

TEST(HardeningCli, ASequenceOfNestedObjectsExitsTwoNamingLineAndColumn) {
  const std::string path = write("deep-objects.json", deepObjects(100000));
  const Result r = run("run --rig ecp750 --sequence " + path);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path + ":1:321: nested deeper than 64 levels"), std::string::npos)
      << r.output;
}

TEST(HardeningCli, ADeeplyNestedRigFileExitsTwoNamingTheRigFile) {
  const std::filesystem::path res = std::filesystem::path(::testing::TempDir()) / "deep-res";
  std::filesystem::create_directories(res / "rigs");
  std::filesystem::copy(std::string(CMGLAB_SOURCE_DIR) + "/resources/rigs", res / "rigs",
                        std::filesystem::copy_options::overwrite_existing);
  const std::string rigFile = (res / "rigs" / "ecp750.json").string();
  std::ofstream(rigFile, std::ios::trunc) << deepObjects(100000);
  const Result r = run("run --rig ecp750 --duration 0", "CMGLAB_RESOURCES=" + res.string() + " ");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(rigFile + ":1:321: nested deeper than 64 levels"), std::string::npos)
      << r.output;
}

TEST(HardeningCli, ASequenceWithTooManyChecksExitsTwoBeforeTheRun) {
  std::string s = R"({"name": "n", "rig": "ecp750", "steps": [{"name": "s", "mode": "hold",
    "duration": 0.1}], "checks": [)";
  for (int i = 0; i < 300; ++i) {
    s += (i ? "," : "") + std::string(R"({"name": "c", "signal": "q1", "below": 1})");
  }
  const std::string path = write("many-checks.json", s + "]}");
  const Result r = run("run --rig ecp750 --sequence " + path);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("300 checks, more than the limit of 256"), std::string::npos) << r.output;
}

TEST(HardeningCli, AnEnvelopeOfAMillionPointsStreamsToTheFileInBoundedMemory) {
  // 100 000 directions = 1.6 million points: the old code kept all of them (about 130 MB);
  // streamed, the process stays at its start-up size whatever the resolution.
  const std::string out = ::testing::TempDir() + "envelope.csv";
  const Result r = run("envelope --rig picosat --resolution 100000 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  // The bound is the plain build's: AddressSanitizer's shadow memory and quarantine of freed
  // blocks add tens of megabytes whatever the resolution (the file is still checked there).
  if (!cmg::test::kAddressSanitizer) {
    EXPECT_LT(r.maxRssKiB, 60 * 1024) << "peak RSS " << r.maxRssKiB << " KiB";
  }
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,z,kind,class,signs");
  std::size_t rows = 0;
  std::string line;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 16u * (100000u + 14u));
  std::remove(out.c_str());
}

TEST(HardeningCli, AnEnvelopeTooLargeForItsDiskIsRefusedBeforeItStarts) {
  // 1e8 directions need at least 77 GB of CSV; the test checks that the refusal names the size
  // (it only runs where the temporary directory has less room than that, as here).
  const Result r = run("envelope --rig picosat --resolution 100000000 --out " +
                       ::testing::TempDir() + "huge.csv");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("huge.csv: --out needs at least"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lower --resolution"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(::testing::TempDir() + "huge.csv"));
}

TEST(HardeningCli, AnEnvelopeResolutionBeyondTheLimitExitsTwo) {
  const Result r = run("envelope --rig picosat --resolution 100000001");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--resolution 100000001 is outside [1, 100000000]"), std::string::npos)
      << r.output;
}

TEST(HardeningCli, AnEnvelopeToAFullDeviceExitsNonZeroNamingTheFile) {
  const Result csv = run("envelope --rig picosat --resolution 2000 --out /dev/full");
  EXPECT_EQ(csv.status, 2) << csv.output;
  EXPECT_NE(csv.output.find("/dev/full: write failed"), std::string::npos) << csv.output;
  const Result summary = run("envelope --rig picosat --resolution 200 --summary /dev/full");
  EXPECT_EQ(summary.status, 2) << summary.output;
  EXPECT_NE(summary.output.find("/dev/full: write failed"), std::string::npos) << summary.output;
}

}  // namespace
