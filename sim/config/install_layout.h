// SPDX-License-Identifier: Apache-2.0
// Where driftlab finds its own files: an installed driftlab (PREFIX/bin/
// driftlab, `cmake --install` or the Debian package) in its prefix, found
// from the executable's own path, so a copied or relocated prefix still
// works; a driftlab in its build tree in the source tree it was built from.
#pragma once

#include <string>

namespace driftlab {

// The install's folders, relative to its prefix, as CMake's GNUInstallDirs
// and DRIFTLAB_INSTALL_PYTHONDIR laid them out at configure time.
enum class InstallFolder { kData, kLib, kLibexec, kPython };

// PREFIX/FOLDER/driftlab/NAME (kPython: PREFIX/FOLDER/NAME) where this
// executable is PREFIX/bin/driftlab and that file exists, else empty.
std::string installed_file(InstallFolder folder, const std::string& name);

// For driftlab inside another program (the Python module in python3): its
// prefix is that of `module_file` where that is
// PREFIX/<python folder>/driftlab/FILE, not the executable's. Another path
// (the build tree's module) changes nothing.
void use_prefix_of_python_module(const std::string& module_file);

// The folder of the robots, worlds, scenarios and examples driftlab ships:
// PREFIX/share/driftlab, else the source tree this build was made from, if it
// is still there, else empty.
std::string shipped_data_folder();

}  // namespace driftlab
