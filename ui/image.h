// RGBA8 images in memory and as PNG files (stb_image / stb_image_write).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tb {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // top row first
};

// Writes a PNG atomically (temp file + rename). Throws UserError naming the path.
void WritePng(const std::string& path, const Image& image);
// Throws UserError naming the path when missing or not a PNG.
Image ReadPng(const std::string& path);

struct ImageDiff {
  int differing_pixels = 0;  // channels differing by more than the tolerance
  int max_channel_diff = 0;
  Image visual;              // red where different, dimmed reference elsewhere
};
ImageDiff CompareImages(const Image& a, const Image& b, int tolerance);

}  // namespace tb
