// SPDX-License-Identifier: Apache-2.0
#include "sim/config/shipped_data.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>

#include "sim/config/config_error.h"
#include "sim/config/install_layout.h"
#include "sim/config/nearest_name.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

const char* extension_of(DataKind kind) { return kind == DataKind::kRobot ? ".urdf" : ".yaml"; }

bool is_file(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error);
}

// DRIFTLAB_PATH's folders, then driftlab's own.
std::vector<std::string> installed_folders() {
  std::vector<std::string> folders;
  if (const char* path = std::getenv("DRIFTLAB_PATH")) {
    const std::string entries = path;
    for (std::size_t begin = 0; begin <= entries.size();) {
      const std::size_t end = std::min(entries.find(':', begin), entries.size());
      if (end > begin) folders.push_back(entries.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  if (const std::string shipped = shipped_data_folder(); !shipped.empty()) folders.push_back(shipped);
  return folders;
}

}  // namespace

const char* data_kind_name(DataKind kind) {
  return kind == DataKind::kScenario ? "scenario" : kind == DataKind::kWorld ? "world" : "robot";
}

const char* data_kind_folder(DataKind kind) {
  return kind == DataKind::kScenario ? "scenarios" : kind == DataKind::kWorld ? "worlds" : "robots";
}

bool is_data_name(const std::string& text) {
  if (text.empty() || text.size() > 255) return false;
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

std::vector<std::string> data_search_folders(const std::string& config_folder) {
  std::vector<std::string> folders = {config_folder.empty() ? "." : config_folder};
  for (std::string& folder : installed_folders()) folders.push_back(std::move(folder));
  return folders;
}

std::string find_data_file(DataKind kind, const std::string& name, const std::string& config_folder) {
  if (!is_data_name(name)) return {};
  const std::string file = name + extension_of(kind);
  const std::vector<std::string> folders = data_search_folders(config_folder);
  if (is_file(fs::path(folders[0]) / file)) return (fs::path(folders[0]) / file).lexically_normal().string();
  for (const std::string& folder : folders) {
    const fs::path candidate = fs::path(folder) / data_kind_folder(kind) / file;
    if (is_file(candidate)) return candidate.lexically_normal().string();
  }
  return {};
}

std::string data_not_found(DataKind kind, const std::string& name, const std::string& config_folder) {
  const std::string file = name + extension_of(kind);
  const std::vector<std::string> folders = data_search_folders(config_folder);
  std::string text = "names no " + std::string(data_kind_name(kind)) + ": looked for " +
                     (fs::path(folders[0]) / file).lexically_normal().string();
  for (const std::string& folder : folders) text += ", " + (fs::path(folder) / data_kind_folder(kind) / file).lexically_normal().string();
  text += " (the config's folder, DRIFTLAB_PATH, then driftlab's own)";
  std::vector<std::string> known;
  for (const auto& [known_name, path] : list_data(kind)) known.push_back(known_name);
  if (const std::string near = nearest_name(name, known); !near.empty()) text += "; did you mean '" + near + "'?";
  return text;
}

std::vector<std::pair<std::string, std::string>> list_data(DataKind kind) {
  std::map<std::string, std::string> found;
  for (const std::string& folder : installed_folders()) {
    std::error_code error;
    const fs::path where = fs::path(folder) / data_kind_folder(kind);
    if (!fs::is_directory(where, error)) continue;
    for (fs::directory_iterator it(where, error), end; !error && it != end; it.increment(error)) {
      const fs::path& file = it->path();
      if (file.extension() != extension_of(kind) || !is_file(file) || !is_data_name(file.stem().string())) continue;
      found.emplace(file.stem().string(), file.lexically_normal().string());  // the first folder wins
    }
  }
  return {found.begin(), found.end()};
}

std::string argument_file(DataKind kind, const std::string& path_or_name) {
  std::error_code error;
  if (!is_data_name(path_or_name) || fs::exists(path_or_name, error)) return path_or_name;
  const std::string path = find_data_file(kind, path_or_name, ".");
  if (path.empty()) throw ConfigError({path_or_name, 0, 0}, "is no file, and " + data_not_found(kind, path_or_name, "."));
  return path;
}

}  // namespace driftlab
