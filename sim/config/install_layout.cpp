// SPDX-License-Identifier: Apache-2.0
#include "sim/config/install_layout.h"

#include <filesystem>

namespace driftlab {

namespace fs = std::filesystem;

namespace {

// PREFIX, where this executable is PREFIX/bin/NAME.
fs::path install_prefix() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error || exe.parent_path().filename() != "bin") return {};
  return exe.parent_path().parent_path();
}

const char* relative_folder(InstallFolder folder) {
  switch (folder) {
    case InstallFolder::kData: return DRIFTLAB_INSTALL_DATADIR;
    case InstallFolder::kLib: return DRIFTLAB_INSTALL_LIBDIR;
    case InstallFolder::kLibexec: return DRIFTLAB_INSTALL_LIBEXECDIR;
    case InstallFolder::kPython: return DRIFTLAB_INSTALL_PYTHONDIR;
  }
  return "";
}

}  // namespace

std::string installed_file(InstallFolder folder, const std::string& name) {
  const fs::path prefix = install_prefix();
  if (prefix.empty()) return {};
  fs::path path = prefix / relative_folder(folder);
  if (folder != InstallFolder::kPython) path /= "driftlab";
  path /= name;
  std::error_code error;
  return fs::exists(path, error) ? path.lexically_normal().string() : std::string();
}

std::string shipped_data_folder() {
  if (const std::string installed = installed_file(InstallFolder::kData, "scenarios"); !installed.empty()) {
    return fs::path(installed).parent_path().string();
  }
  std::error_code error;
  if (fs::is_directory(fs::path(DRIFTLAB_SOURCE_TREE) / "scenarios", error)) return DRIFTLAB_SOURCE_TREE;
  return {};
}

}  // namespace driftlab
