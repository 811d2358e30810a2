// SPDX-License-Identifier: Apache-2.0
#include "tools/output_file.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "sim/model/png_codec.h"

namespace driftlab {

void check_output_file(const std::string& path, const std::string& signature) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path folder = fs::path(path).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, error)) {
    throw std::runtime_error(path + ": its folder " + folder.string() + " does not exist (or is not a folder); make it first");
  }
  const fs::file_status status = fs::symlink_status(path, error);
  if (fs::exists(status)) {
    if (!fs::is_regular_file(status)) {
      throw std::runtime_error(path + ": exists and is not a plain file; refusing to replace it");
    }
    // Enough of the file for its signature and, in a PNG, the chunks before
    // its image (a PNG of the user's begins as driftlab's do: its text says whose).
    std::ifstream in(path, std::ios::binary);
    std::string head(std::max<std::size_t>(signature.size(), 64 << 10), '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const bool ours = head.compare(0, signature.size(), signature) == 0 && head.size() >= signature.size() &&
                      (signature != kPngSignature || png_written_by_driftlab(head));
    if (!ours) {
      throw std::runtime_error(path + ": exists and is not a file driftlab wrote; refusing to replace it");
    }
  }
}

void write_output_file(const std::string& path, const std::string& text, const std::string& signature) {
  check_output_file(path, signature);
  const std::string temporary = path + ".partial-" + std::to_string(::getpid());
  std::ofstream out(temporary, std::ios::binary);
  out << text;
  out.close();
  if (!out || std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot write file");
  }
}

}  // namespace driftlab
