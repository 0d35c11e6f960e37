// SPDX-License-Identifier: MIT
// `cmglab runs export` with the real binary: bad input (an unknown --format or --mat-version,
// an output that cannot be created) exits 2 naming the value or the file for every format; the
// MAT module is loaded only by a MAT export (no headless command maps libmatio or HDF5); a
// missing module is one clear line; a CSV to a device gets no sidecar. The contents of the
// files are checked by tools that are not cmglab in tests/integration/exports.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/runs/cli.h"
#include "tests/support/sanitizer.h"

namespace cmg::testing {
namespace {

namespace fs = std::filesystem;

// Sets an environment variable for the cmglab processes this test starts (each test runs in a
// process of its own under ctest).
struct ScopedEnv {
  std::string name;
  ScopedEnv(const char* n, const std::string& value) : name(n) { ::setenv(n, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

TEST(runs_Export, AnUnknownFormatOrMatVersionExitsTwoNamingTheValue) {
  const std::string runs = makeTempDir("cmglab-runs");
  ASSERT_FALSE(recordEcpRun(runs, 0.1).empty());
  CliResult r = cmglab(
      {"runs", "export", "latest", "--format", "hdf5", "--out", runs + "/x", "--runs-dir", runs});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--format 'hdf5': expected csv, mat, mat73 or mcap"), std::string::npos)
      << r.err;
  r = cmglab({"runs", "export", "latest", "--format", "mat", "--mat-version", "7", "--out",
              runs + "/x.mat", "--runs-dir", runs});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--mat-version '7': expected 5 or 7.3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(runs + "/x.mat"));
  fs::remove_all(runs);
}

TEST(runs_Export, AnOutputThatCannotBeCreatedExitsTwoNamingTheFileForEveryFormat) {
  const std::string runs = makeTempDir("cmglab-runs");
  ASSERT_FALSE(recordEcpRun(runs, 0.1).empty());
  const std::string out = runs + "/no-such-dir/out";
  for (const char* format : {"csv", "mat", "mat73", "mcap"}) {
    const CliResult r =
        cmglab({"runs", "export", "latest", "--format", format, "--out", out, "--runs-dir", runs});
    EXPECT_EQ(r.status, 2) << format << ": " << r.err;
    EXPECT_NE(r.err.find(out), std::string::npos) << format << ": " << r.err;
  }
  fs::remove_all(runs);
}

TEST(runs_Export, OnlyAMatExportLoadsLibmatioAndHdf5) {
  const std::string runs = makeTempDir("cmglab-runs");
  ASSERT_FALSE(recordEcpRun(runs, 0.1).empty());
  // ld.so names every library it loads (also by dlopen) with LD_DEBUG=libs.
  ScopedEnv debug("LD_DEBUG", "libs");
  // Under ASan, LeakSanitizer's exit-time tracer crashed now and then in these LD_DEBUG children
  // ("Tracer caught signal 11" in 2 of 4 runs of this test; 22 direct runs of the same commands
  // did not): a failure of the sanitizer runtime, not a finding. These children skip the leak
  // check; the same commands are leak-checked in the other export tests.
  const char* asanOptions = std::getenv("ASAN_OPTIONS");
  const bool hadAsanOptions = asanOptions != nullptr;
  const std::string savedAsanOptions = hadAsanOptions ? asanOptions : "";
  if (cmg::test::kAddressSanitizer)
    ::setenv("ASAN_OPTIONS", (savedAsanOptions + ":detect_leaks=0").c_str(), 1);
  const auto loads = [](const CliResult& r, const char* lib) {
    return r.err.find(lib) != std::string::npos;
  };
  CliResult r = cmglab({"run", "--rig", "ecp750", "--duration", "0.01", "--runs-dir", runs});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("calling init"), std::string::npos) << "LD_DEBUG had no effect";
  EXPECT_FALSE(loads(r, "libmatio")) << "cmglab run loaded libmatio";
  EXPECT_FALSE(loads(r, "libhdf5")) << "cmglab run loaded HDF5";
  for (const char* format : {"csv", "mcap"}) {
    r = cmglab({"runs", "export", "latest", "--format", format, "--out", runs + "/o." + format,
                "--runs-dir", runs});
    EXPECT_EQ(r.status, 0) << format;
    EXPECT_FALSE(loads(r, "libmatio")) << format << " export loaded libmatio";
    EXPECT_FALSE(loads(r, "libhdf5")) << format << " export loaded HDF5";
  }
  r = cmglab({"runs", "export", "latest", "--format", "mat73", "--out", runs + "/o.mat",
              "--runs-dir", runs});
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(loads(r, "libcmglab_mat.so")) << "the MAT module was not loaded";
  EXPECT_TRUE(loads(r, "libmatio")) << "the MAT export did not load libmatio";
  EXPECT_TRUE(loads(r, "libhdf5")) << "the MAT v7.3 export did not load HDF5";
  if (cmg::test::kAddressSanitizer) {
    if (hadAsanOptions)
      ::setenv("ASAN_OPTIONS", savedAsanOptions.c_str(), 1);
    else
      ::unsetenv("ASAN_OPTIONS");
  }
  fs::remove_all(runs);
}

TEST(runs_Export, AMissingMatModuleExitsTwoSayingWhereItLookedAndWritesNothing) {
  const std::string runs = makeTempDir("cmglab-runs");
  ASSERT_FALSE(recordEcpRun(runs, 0.1).empty());
  const std::string missing = runs + "/lib/libcmglab_mat.so";
  ScopedEnv module("CMGLAB_MAT_MODULE", missing);
  const CliResult r = cmglab({"runs", "export", "latest", "--format", "mat", "--out",
                              runs + "/o.mat", "--runs-dir", runs});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("MAT export needs the module libcmglab_mat.so, not found (looked in: " +
                       missing + ")"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--format csv or mcap"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(runs + "/o.mat"));
  fs::remove_all(runs);
}

TEST(runs_Export, ACsvToARegularFileGetsItsSidecarAndOneToADeviceNone) {
  const std::string runs = makeTempDir("cmglab-runs");
  ASSERT_FALSE(recordEcpRun(runs, 0.1).empty());
  CliResult r = cmglab({"runs", "export", "latest", "--format", "csv", "--out", runs + "/o.csv",
                        "--runs-dir", runs});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(runs + "/o.csv.meta.json"));
  EXPECT_NE(r.err.find("o.csv.meta.json"), std::string::npos) << r.err;
  r = cmglab(
      {"runs", "export", "latest", "--format", "csv", "--out", "/dev/null", "--runs-dir", runs});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("meta.json"), std::string::npos) << r.err;
  // --record FILE.csv is an export too: its sidecar is there.
  r = cmglab({"run", "--rig", "ecp750", "--duration", "0.01", "--runs-dir", runs, "--record",
              runs + "/rec.csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(runs + "/rec.csv.meta.json"));
  fs::remove_all(runs);
}

}  // namespace
}  // namespace cmg::testing
