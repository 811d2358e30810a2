// SPDX-License-Identifier: Apache-2.0
// PNG encoding with libpng.
#pragma once

#include <string>

#include "sim/render/rgba_image.h"

namespace driftlab {

// The PNG file's bytes; throws std::runtime_error if libpng fails.
std::string encode_png(const RgbaImage& image);

}  // namespace driftlab
