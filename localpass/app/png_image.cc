// localpass/app/png_image.cc — see png_image.h.
#include "png_image.h"

#include <png.h>

#include <algorithm>
#include <cstddef>

#include "files.h"
#include "nusselt/robust/error.h"

namespace nusselt::app {

RgbImage::RgbImage(int width, int height, Rgb8 fill)
    : width_(width),
      height_(height),
      bytes_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
  if (width <= 0 || height <= 0) {
    throw Error(ErrorCode::kPrecondition, "RgbImage: width and height must be positive");
  }
  FillRect(0, 0, width, height, fill);
}

void RgbImage::Set(int x, int y, Rgb8 c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                          static_cast<std::size_t>(x)) *
                         3;
  bytes_[at] = c.r;
  bytes_[at + 1] = c.g;
  bytes_[at + 2] = c.b;
}

void RgbImage::FillRect(int x0, int y0, int w, int h, Rgb8 c) {
  const int x1 = std::min(width_, x0 + w), y1 = std::min(height_, y0 + h);
  for (int y = std::max(0, y0); y < y1; ++y) {
    for (int x = std::max(0, x0); x < x1; ++x) Set(x, y, c);
  }
}

void WritePng(const RgbImage& image, const std::string& path) {
  // libpng's simplified API: no setjmp, errors come back in image.message.
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  const png_int_32 row_stride = image.width() * 3;
  // Written whole or not at all (files.h): a failure leaves no partial image under `path`.
  WriteFileAtomically(path, [&](const std::string& temp) {
    if (png_image_write_to_file(&png, temp.c_str(), 0, image.bytes().data(), row_stride, nullptr) ==
        0) {
      const std::string message = png.message;
      png_image_free(&png);
      throw Error(ErrorCode::kBadFile, path + ": cannot write the PNG (" + message + ")");
    }
  });
}

}  // namespace nusselt::app
