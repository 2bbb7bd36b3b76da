// localpass/app/png_image.h — a small 8-bit RGB raster and its PNG writer (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nusselt::app {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

// Row-major RGB image, (0, 0) at the top left.
class RgbImage {
 public:
  // Precondition: width > 0 and height > 0.
  RgbImage(int width, int height, Rgb8 fill);

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  // Pixels outside the image are ignored.
  void Set(int x, int y, Rgb8 c);
  // Fills the w x h rectangle with its top left corner at (x0, y0), clipped to the image.
  void FillRect(int x0, int y0, int w, int h, Rgb8 c);

 private:
  int width_, height_;
  std::vector<std::uint8_t> bytes_;
};

// Writes the image as an 8-bit RGB PNG, whole or not at all (files.h WriteFileAtomically: an
// existing regular file is replaced, a folder is not). Throws nusselt::Error kBadFile
// "PATH: reason" (libpng's message, or the system's) when the file cannot be written.
void WritePng(const RgbImage& image, const std::string& path);

}  // namespace nusselt::app
