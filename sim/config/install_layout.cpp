// SPDX-License-Identifier: Apache-2.0
#include "sim/config/install_layout.h"

#include <filesystem>

namespace driftlab {

namespace fs = std::filesystem;

namespace {

fs::path& module_prefix() {
  static fs::path prefix;
  return prefix;
}

// PREFIX, where this executable is PREFIX/bin/NAME (or the Python module says).
fs::path install_prefix() {
  if (!module_prefix().empty()) return module_prefix();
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

void use_prefix_of_python_module(const std::string& module_file) {
  const fs::path folder = fs::path(module_file).lexically_normal().parent_path();
  if (folder.filename() != "driftlab") return;
  fs::path prefix = folder.parent_path();
  for (fs::path part = DRIFTLAB_INSTALL_PYTHONDIR; !part.empty() && part != part.root_path(); part = part.parent_path()) {
    if (prefix.filename() != part.filename()) return;
    prefix = prefix.parent_path();
  }
  module_prefix() = prefix;
}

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
