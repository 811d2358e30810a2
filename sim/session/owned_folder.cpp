// SPDX-License-Identifier: Apache-2.0
#include "sim/session/owned_folder.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace driftlab {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMostEntries = 1'000'000;  // a run folder holds tens; a sweep folder, a handful

std::string header(const std::string& kind) { return "# driftlab " + kind + ": driftlab wrote every path below\n"; }

// Every path under `folder`, relative, in a stable order; symbolic links are
// listed, never followed.
std::vector<std::string> entries_under(const fs::path& folder) {
  std::vector<std::string> entries;
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder, fs::directory_options::none, error), end; !error && it != end;
       it.increment(error)) {
    entries.push_back(it->path().lexically_relative(folder).generic_string());
    if (entries.size() > kMostEntries) break;
  }
  if (error) throw std::runtime_error(folder.string() + ": cannot list it: " + error.message());
  std::sort(entries.begin(), entries.end());
  return entries;
}

bool is_inside(const fs::path& inner, const fs::path& outer) {
  const fs::path relative = inner.lexically_relative(outer);
  return !relative.empty() && *relative.begin() != "..";
}

fs::path absolute_normal(const fs::path& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();  // "runs/x/" names runs/x
  return absolute;
}

}  // namespace

bool same_or_inside(const fs::path& inner, const fs::path& outer) {
  const fs::path a = absolute_normal(inner), b = absolute_normal(outer);
  return a == b || is_inside(a, b);
}

FolderLock::FolderLock(const fs::path& target, const std::string& kind) {
  const fs::path absolute = absolute_normal(target);
  path_ = (absolute.parent_path() / ("." + absolute.filename().string() + ".driftlab-lock")).string();
  std::error_code error;
  fs::create_directories(absolute.parent_path(), error);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot create the lock of " + target.string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    [[maybe_unused]] const ssize_t got = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(target.string() + ": another driftlab (pid " + std::string(pid) + ") is writing this " +
                             kind + "; refusing to share it");
  }
  const std::string own = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t put = ::pwrite(fd_, own.data(), own.size(), 0);
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while held: a writer that opens it now finds the next one free
  ::close(fd_);
}

void check_replaceable(const fs::path& target, const std::string& kind) {
  std::error_code error;
  const fs::path absolute = fs::absolute(target, error).lexically_normal();
  const fs::path here = fs::current_path(error);
  if (!error && (absolute == here || is_inside(here, absolute) || absolute == absolute.root_path())) {
    throw std::runtime_error(target.string() + ": is the current folder or holds it; refusing to replace it");
  }
  const fs::file_status status = fs::symlink_status(target, error);
  if (status.type() == fs::file_type::not_found) return;
  if (status.type() != fs::file_type::directory) {
    throw std::runtime_error(target.string() + ": exists and is not a folder; refusing to replace it");
  }
  std::ifstream marker(target / kOwnedFolderMarker, std::ios::binary);
  std::string first;
  if (!marker || !std::getline(marker, first) || first + "\n" != header(kind)) {
    throw std::runtime_error(target.string() + ": exists and is not a " + kind + " driftlab wrote (no " +
                             kOwnedFolderMarker + " marker of one); refusing to replace it");
  }
  std::set<std::string> listed = {kOwnedFolderMarker};
  for (std::string line; std::getline(marker, line);) listed.insert(line);
  std::vector<std::string> foreign;
  for (const std::string& entry : entries_under(target)) {
    if (!listed.count(entry)) foreign.push_back(entry);
  }
  if (!foreign.empty()) {
    std::string names;
    for (std::size_t i = 0; i < foreign.size() && i < 3; ++i) names += (i ? ", " : "") + foreign[i];
    if (foreign.size() > 3) names += " and " + std::to_string(foreign.size() - 3) + " more";
    throw std::runtime_error(target.string() + ": holds what driftlab did not write there (" + names +
                             "); refusing to replace it");
  }
}

void write_owned_marker(const fs::path& folder, const std::string& kind) {
  std::ostringstream text;
  text << header(kind);
  for (const std::string& entry : entries_under(folder)) {
    if (entry != kOwnedFolderMarker) text << entry << "\n";
  }
  std::ofstream out(folder / kOwnedFolderMarker, std::ios::binary | std::ios::trunc);
  out << text.str();
  out.close();
  if (!out) throw std::runtime_error((folder / kOwnedFolderMarker).string() + ": cannot write file");
}

namespace {

const char kStagingHeader[] = "# driftlab staging folder: removed if its run ends unfinished\n";

bool is_staging_folder(const fs::path& folder) {
  std::error_code error;
  if (fs::is_symlink(folder, error) || !fs::is_directory(folder, error)) return false;
  std::ifstream marker(folder / kStagingMarker, std::ios::binary);
  std::string first;
  return marker && std::getline(marker, first) && first + "\n" == kStagingHeader;
}

}  // namespace

void create_staging_folder(const fs::path& staging) {
  std::error_code error;
  if (fs::symlink_status(staging, error).type() != fs::file_type::not_found) {
    if (!is_staging_folder(staging)) {
      throw std::runtime_error(staging.string() + ": exists and is not a staging folder driftlab made (no " + kStagingMarker +
                               " marker); refusing to remove it");
    }
    fs::remove_all(staging);
  }
  if (!fs::create_directory(staging, error)) throw std::runtime_error(staging.string() + ": cannot create directory: " + error.message());
  std::ofstream out(staging / kStagingMarker, std::ios::binary | std::ios::trunc);
  out << kStagingHeader;
  out.close();
  if (!out) throw std::runtime_error((staging / kStagingMarker).string() + ": cannot write file");
}

void seal_staging_folder(const fs::path& staging) { fs::remove(staging / kStagingMarker); }

std::size_t remove_stale_staging(const fs::path& target) {
  const fs::path absolute = absolute_normal(target);
  const std::string prefix = absolute.filename().string() + ".partial-";
  std::size_t removed = 0;
  std::error_code error;
  for (fs::directory_iterator it(absolute.parent_path(), error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size() || name.size() > prefix.size() + 9) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    if (is_staging_folder(it->path())) removed += fs::remove_all(it->path(), ignored) > 0;
  }
  return removed;
}

void replace_owned_folder(const fs::path& staging, const fs::path& target, const std::string& kind) {
  check_replaceable(target, kind);
  std::error_code error;
  if (fs::exists(target, error)) fs::remove_all(target);
  fs::rename(staging, target);
}

}  // namespace driftlab
