// PNG files from RGB pixels, through libpng.
#pragma once

#include <string>

#include "render/rgb_image.h"

namespace spmtwin::render {

// Writes `image` to `path`; throws std::runtime_error naming the file on failure.
// `compression` is zlib's level (1 fast .. 9 small); `all_filters`: libpng's adaptive choice
// among its five row filters (a few % smaller, ~2x the time), else the `up` filter only.
void WritePng(const RgbImage& image, const std::string& path, int compression = 1,
              bool all_filters = false);

// Reads an 8-bit RGB or RGBA PNG (alpha dropped); throws std::runtime_error on failure.
RgbImage ReadPng(const std::string& path);

}  // namespace spmtwin::render
