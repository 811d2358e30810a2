// SPDX-License-Identifier: Apache-2.0
// Folders driftlab writes whole (run folders, sweep folders) and may later
// replace: each carries a marker, `.driftlab`, naming its kind and listing
// every file driftlab wrote there. A folder is replaced only when its marker
// says it is of the kind being written and it holds nothing the marker does
// not list: a file the user added, or a folder driftlab never made, is never
// deleted. The current folder, and any folder above it, is never replaced.
#pragma once

#include <filesystem>
#include <string>

namespace driftlab {

inline constexpr char kOwnedFolderMarker[] = ".driftlab";

// Throws std::runtime_error, one line naming `target`, unless it does not
// exist or is a folder of this `kind` ("run folder", "sweep folder") that
// holds only what its marker lists.
void check_replaceable(const std::filesystem::path& target, const std::string& kind);

// Writes the marker into `folder`, listing every file and folder under it.
void write_owned_marker(const std::filesystem::path& folder, const std::string& kind);

// Whether `inner` is `outer` or lies inside it (both made absolute).
bool same_or_inside(const std::filesystem::path& inner, const std::filesystem::path& outer);

// One writer at a time for an output folder: an exclusive lock (flock) on a
// hidden file beside it, `.<name>.driftlab-lock`, held for the writer's life.
// A second driftlab writing the same folder is refused at once, naming the
// first one's pid; a lock of a process that died is free again.
class FolderLock {
 public:
  FolderLock(const std::filesystem::path& target, const std::string& kind);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  std::string path_;
  int fd_ = -1;
};

// A staging folder (`<target>.partial-PID`, where a run folder is written
// before it is renamed into place) carries its own marker from the moment it
// is made, `.driftlab-staging`, so that only driftlab's own is ever removed.
inline constexpr char kStagingMarker[] = ".driftlab-staging";

// Makes `staging`, marked. One already there is removed when it carries the
// marker; anything else of that name is the user's: std::runtime_error.
void create_staging_folder(const std::filesystem::path& staging);
// Takes the staging marker out, before the folder's own marker is written.
void seal_staging_folder(const std::filesystem::path& staging);

// Removes `<target>.partial-PID` folders whose process has ended and that
// carry the staging marker: the half-written staging of a run that was
// killed, never a result, and never a folder of the user's that happens to
// have such a name. Call it holding the target's FolderLock. Returns how
// many it removed.
std::size_t remove_stale_staging(const std::filesystem::path& target);

// Replaces `target` (checked again) by `staging`, which carries its marker.
void replace_owned_folder(const std::filesystem::path& staging, const std::filesystem::path& target,
                          const std::string& kind);

}  // namespace driftlab
