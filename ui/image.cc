#include "ui/image.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <stb/stb_image_write.h>
#include <stb/stb_image.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {

namespace {
void AppendBytes(void* ctx, void* data, int size) {
  auto* out = static_cast<std::string*>(ctx);
  out->append(static_cast<const char*>(data), size_t(size));
}
}  // namespace

void WritePng(const std::string& path, const Image& image) {
  std::string bytes;
  if (!stbi_write_png_to_func(AppendBytes, &bytes, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    ThrowUserError(path, "", "PNG encoding failed");
  auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !tb::Exists(parent))
    ThrowUserError(path, "", "folder '" + parent.string() + "' does not exist");
  WriteFileAtomic(path, bytes);
}

Image ReadPng(const std::string& path) {
  Image img;
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &img.width, &img.height, &n, 4);
  if (!data) ThrowUserError(path, "", std::string("cannot read PNG: ") + stbi_failure_reason());
  img.rgba.assign(data, data + size_t(img.width) * img.height * 4);
  stbi_image_free(data);
  return img;
}

ImageDiff CompareImages(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  if (a.width != b.width || a.height != b.height) {
    d.differing_pixels = std::max(a.width * a.height, b.width * b.height);
    d.max_channel_diff = 255;
    return d;
  }
  d.visual = a;
  for (size_t i = 0; i < a.rgba.size(); i += 4) {
    int m = 0;
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])));
    d.max_channel_diff = std::max(d.max_channel_diff, m);
    if (m > tolerance) {
      ++d.differing_pixels;
      d.visual.rgba[i] = 255;
      d.visual.rgba[i + 1] = 0;
      d.visual.rgba[i + 2] = 0;
    } else {
      for (int c = 0; c < 3; ++c) d.visual.rgba[i + c] = uint8_t(a.rgba[i + c] / 3);
    }
    d.visual.rgba[i + 3] = 255;
  }
  return d;
}

}  // namespace tb
