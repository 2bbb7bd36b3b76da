// nusselt/localpass/image.h — linear float images and the renderer's image files.
//
// - PFM (Portable Float Map, the colour variant "PF"): the header "PF\nW H\n-1\n" (the negative
//   scale marks little-endian floats), then H rows of W RGB triples of IEEE binary32, the BOTTOM
//   row first (the format's convention). Image rows are stored top first in memory; the writer
//   and reader flip. Values are the images' doubles rounded to float (round to nearest).
// - Tone-mapped PNG: 8-bit sRGB of the radiance L = B / pi a pinhole camera sees from a diffuse
//   surface of radiosity B (W m^-2 -> W m^-2 sr^-1), scaled by 2^exposure and clipped to [0, 1],
//   then encoded with the sRGB transfer function (IEC 61966-2-1) and rounded to nearest.
// - Heat map PNG: a scalar per pixel (e.g. patches projected) through a fixed colour ramp
//   (dark blue - cyan - yellow - red, linear in the value between 0 and the maximum), with a
//   colour bar on the right labelled with 0, the middle and the maximum.
//
// Every file is written to a temporary file beside the target ("PATH.tmp-PID") and renamed over
// PATH only once complete, so a failed or interrupted write never leaves a partial file under
// PATH (WriteFileAtomically). WriteFilesAtomically does this for a set of files: all are written
// to temporaries first, and only when every one is complete are they renamed into place.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nusselt/scene/scene.h"

namespace nusselt::localpass {

using robust::Vec3;

// A width x height RGB image of doubles, row 0 at the top.
class RgbImage {
 public:
  RgbImage() = default;
  // Throws nusselt::Error kPrecondition unless width > 0 and height > 0.
  RgbImage(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  Vec3& at(int col, int row) { return pixels_[Index(col, row)]; }
  const Vec3& at(int col, int row) const { return pixels_[Index(col, row)]; }

 private:
  std::size_t Index(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(col);
  }
  int width_ = 0, height_ = 0;
  std::vector<Vec3> pixels_;
};

// Writes bytes to PATH through a temporary file and a rename (file comment). Throws
// nusselt::Error kBadFile naming PATH and the system's reason (a missing folder, no permission).
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// Writes every (path, bytes) of files: all temporaries first, then the renames (file comment).
// On an error no temporary is left and no file of the set has been renamed into place, except
// when a rename itself fails after others succeeded (then the message says which).
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

// The PFM bytes of image (file comment).
std::string EncodePfm(const RgbImage& image);
void WritePfm(const RgbImage& image, const std::string& path);
// Reads a colour PFM of either byte order. Throws nusselt::Error kBadFile naming the path and
// what is wrong (not "PF", bad size or scale, truncated data).
RgbImage ReadPfm(const std::string& path);

// The 8-bit sRGB value (0..255) of a linear value v in [0, 1] (clipped outside).
int SrgbByte(double v);

// Tone-mapped sRGB PNG of the radiosity image B (file comment): its bytes, or written to path.
std::string EncodeTonemappedPng(const RgbImage& radiosity, double exposure);
void WriteTonemappedPng(const RgbImage& radiosity, double exposure, const std::string& path);

// Heat map PNG of values (width * height, row 0 first, each >= 0) with a colour bar. Throws
// nusselt::Error kPrecondition when the sizes do not match.
std::string EncodeHeatMapPng(const std::vector<double>& values, int width, int height);
void WriteHeatMapPng(const std::vector<double>& values, int width, int height,
                     const std::string& path);

}  // namespace nusselt::localpass
