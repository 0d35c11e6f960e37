// SPDX-License-Identifier: MIT
#pragma once
// Where cmglab finds its rig files and sequence presets.
//
// Search order: $CMGLAB_RESOURCES, then <executable dir>/../share/cmglab/resources (the installed
// layout: /usr/bin/cmglab finds /usr/share/cmglab/resources) and <executable dir>/../resources,
// then — only for a binary inside the build tree it was built in — the source tree's resources/
// compiled in as CMGLAB_RESOURCE_DIR. An installed or packaged binary therefore never reads the
// build machine's checkout. Thread: any.
//
// Beside the shipped presets, a user's and a site's own sequences are picked up from the XDG data
// directories (XDG Base Directory Specification): $XDG_DATA_HOME/cmglab/sequences/<rig>/
// (default ~/.local/share/cmglab/sequences/<rig>/), then <dir>/cmglab/sequences/<rig>/ for each
// entry of $XDG_DATA_DIRS (default /usr/local/share:/usr/share).

#include <string>
#include <vector>

namespace cmg::core {

/// The resources directory (without trailing slash). Throws InputError if none exists.
std::string resourceDir();
/// For cmglab code loaded into another program (the Python module `cmglab` inside python3): the
/// directory of that shared library takes the executable's place in the search above — so
/// /usr/bin/python3 does not find an installed /usr/share/cmglab for a module of a build tree.
/// Candidates then: $CMGLAB_RESOURCES, <dir>/../../../share/cmglab/resources (a module installed
/// in <prefix>/lib/python3/dist-packages), and the source tree's resources/ when <dir> is inside
/// the build tree. Call once when the library is loaded (before any run); empty: the executable.
void setLibraryDir(const std::string& dir);
/// resources/rigs/<rig>.json
std::string rigFilePath(const std::string& rig);
/// resources/sequences/<rig>/ (may not exist)
std::string presetDir(const std::string& rig);
/// Preset sequence files shipped for a rig (presetDir), sorted by name.
std::vector<std::string> presetFiles(const std::string& rig);
/// The XDG sequence directories of a rig, most specific first ($XDG_DATA_HOME, then each
/// $XDG_DATA_DIRS entry; relative entries are ignored, as the specification says). They need not
/// exist.
std::vector<std::string> userPresetDirs(const std::string& rig);
/// What the GUI's preset picker offers: presetFiles(rig), then the `.json` files of each
/// userPresetDirs(rig) directory in that order (each directory sorted by name). A directory that
/// does not exist or cannot be read contributes nothing; an unreadable resources directory
/// leaves only the user's files.
std::vector<std::string> availablePresetFiles(const std::string& rig);
/// `--sequence` of `cmglab run`: a path is returned as it is; a bare name ("single-loop", no
/// '/' and no ".json", and no such file in the working directory) names the first of
/// availablePresetFiles(rig) with that stem, so that an installed cmglab runs its presets without
/// the user knowing where they live. A name that matches no preset is returned as it is (reading
/// it then fails naming it).
std::string resolveSequenceArgument(const std::string& rig, const std::string& argument);

}  // namespace cmg::core
