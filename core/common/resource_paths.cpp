// SPDX-License-Identifier: MIT
#include "core/common/resource_paths.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include <unistd.h>

#include "core/common/errors.h"

namespace fs = std::filesystem;

namespace cmg::core {
namespace {

// setLibraryDir(): set at import, read by every resourceDir() (any thread; never on a tick).
std::mutex libraryDirMutex;
std::string libraryDirValue;

fs::path libraryDir() {
  const std::lock_guard<std::mutex> lock(libraryDirMutex);
  return libraryDirValue;
}

fs::path executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

#if defined(CMGLAB_RESOURCE_DIR) && defined(CMGLAB_BUILD_TREE)
/// True when `dir` is `root` or below it (both made absolute and normalised first).
bool isInside(const fs::path& dir, const fs::path& root) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  if (ec) return false;
  const fs::path r = fs::weakly_canonical(root, ec);
  if (ec) return false;
  auto di = d.begin();
  for (auto ri = r.begin(); ri != r.end(); ++ri, ++di) {
    if (ri->empty()) continue;  // a trailing separator
    if (di == d.end() || *di != *ri) return false;
  }
  return true;
}
#endif

std::vector<std::string> jsonFilesIn(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::error_code typeEc;
    if (entry.path().extension() == ".json" && entry.is_regular_file(typeEc))
      out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void setLibraryDir(const std::string& dir) {
  const std::lock_guard<std::mutex> lock(libraryDirMutex);
  libraryDirValue = dir;
}

std::string resourceDir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("CMGLAB_RESOURCES"); env && *env) candidates.emplace_back(env);
  const fs::path libDir = libraryDir();
  // A library inside another program: the program's own directory says nothing about cmglab.
  const fs::path exeDir = libDir.empty() ? executableDir() : libDir;
  if (!libDir.empty()) {
    candidates.push_back(libDir / ".." / ".." / ".." / "share" / "cmglab" / "resources");
  } else if (!exeDir.empty()) {
    candidates.push_back(exeDir / ".." / "share" / "cmglab" / "resources");
    candidates.push_back(exeDir / ".." / "resources");
  }
#if defined(CMGLAB_RESOURCE_DIR) && defined(CMGLAB_BUILD_TREE)
  // The checkout's resources/ serve the binaries of its own build tree (build/cmglab, the tests)
  // only: a package built from this tree must find its installed copy, or fail saying so.
  if (!exeDir.empty() && isInside(exeDir, CMGLAB_BUILD_TREE))
    candidates.emplace_back(CMGLAB_RESOURCE_DIR);
#endif
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(c / "rigs", ec)) return fs::weakly_canonical(c).string();
  }
  throw InputError("cannot find cmglab resources (set CMGLAB_RESOURCES to the resources/ folder)");
}

std::string rigFilePath(const std::string& rig) {
  return resourceDir() + "/rigs/" + rig + ".json";
}

std::string presetDir(const std::string& rig) {
  return resourceDir() + "/sequences/" + rig;
}

std::vector<std::string> presetFiles(const std::string& rig) {
  return jsonFilesIn(presetDir(rig));
}

std::vector<std::string> userPresetDirs(const std::string& rig) {
  std::vector<std::string> out;
  const fs::path tail = fs::path("cmglab") / "sequences" / rig;
  const char* dataHome = std::getenv("XDG_DATA_HOME");
  if (dataHome && *dataHome && fs::path(dataHome).is_absolute()) {
    out.push_back((fs::path(dataHome) / tail).string());
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    out.push_back((fs::path(home) / ".local" / "share" / tail).string());
  }
  const char* dataDirs = std::getenv("XDG_DATA_DIRS");
  const std::string dirs = dataDirs && *dataDirs ? dataDirs : "/usr/local/share:/usr/share";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path dir = dirs.substr(start, end - start);
    if (dir.is_absolute()) {
      const std::string full = (dir / tail).string();
      if (std::find(out.begin(), out.end(), full) == out.end()) out.push_back(full);
    }
    start = end + 1;
  }
  return out;
}

std::vector<std::string> availablePresetFiles(const std::string& rig) {
  std::vector<std::string> out;
  try {
    out = presetFiles(rig);
  } catch (const InputError&) {
    // No resources: the user's own presets are still offered.
  }
  for (const auto& dir : userPresetDirs(rig)) {
    for (auto& f : jsonFilesIn(dir)) out.push_back(std::move(f));
  }
  return out;
}

std::string resolveSequenceArgument(const std::string& rig, const std::string& argument) {
  std::error_code ec;
  if (argument.empty() || argument.find('/') != std::string::npos ||
      fs::path(argument).extension() == ".json" || fs::exists(argument, ec))
    return argument;
  for (const auto& f : availablePresetFiles(rig))
    if (fs::path(f).stem() == argument) return f;
  return argument;
}

}  // namespace cmg::core
