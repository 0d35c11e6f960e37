// SPDX-License-Identifier: MIT
// Where cmglab code loaded into another program finds its resources (setLibraryDir,
// core/common/resource_paths.h): the Python module inside /usr/bin/python3 looks beside itself,
// never beside python3. ctest runs every test of this binary in a process of its own, so the
// library directory one test sets does not reach the next.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "core/common/errors.h"
#include "core/common/resource_paths.h"

namespace fs = std::filesystem;

namespace cmg::core {
namespace {

class LibraryResources : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("CMGLAB_RESOURCES");
    root_ = fs::temp_directory_path() /
            ("cmglab-library-resources-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(root_ / "lib/python3/dist-packages");
  }
  void TearDown() override {
    setLibraryDir("");
    fs::remove_all(root_);
  }
  fs::path root_;
};

TEST_F(LibraryResources, AnInstalledModuleFindsTheResourcesOfItsOwnPrefix) {
  fs::create_directories(root_ / "share/cmglab/resources/rigs");
  setLibraryDir((root_ / "lib/python3/dist-packages").string());
  EXPECT_EQ(resourceDir(), fs::weakly_canonical(root_ / "share/cmglab/resources").string());
}

TEST_F(LibraryResources, AModuleOutsideTheBuildTreeDoesNotFallBackOnTheCheckout) {
  // This test binary lives in the build tree, so without a library directory the checkout's
  // resources/ serve it; a library elsewhere (a copied or installed module) must not get them.
  ASSERT_NO_THROW(resourceDir());
  setLibraryDir((root_ / "lib/python3/dist-packages").string());
  EXPECT_THROW(resourceDir(), InputError);
}

TEST_F(LibraryResources, AModuleInsideTheBuildTreeUsesTheCheckoutsResources) {
  const std::string checkout = resourceDir();  // this binary is inside the build tree
  setLibraryDir(fs::read_symlink("/proc/self/exe").parent_path().string());
  EXPECT_EQ(resourceDir(), checkout);
}

TEST_F(LibraryResources, CmglabResourcesStillComesFirst) {
  fs::create_directories(root_ / "share/cmglab/resources/rigs");
  fs::create_directories(root_ / "mine/rigs");
  ::setenv("CMGLAB_RESOURCES", (root_ / "mine").c_str(), 1);
  setLibraryDir((root_ / "lib/python3/dist-packages").string());
  EXPECT_EQ(resourceDir(), fs::weakly_canonical(root_ / "mine").string());
}

}  // namespace
}  // namespace cmg::core
