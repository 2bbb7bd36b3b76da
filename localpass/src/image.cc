// localpass/src/image.cc — see image.h.
#include "nusselt/localpass/image.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "nusselt/robust/error.h"

namespace nusselt::localpass {
namespace {

[[noreturn]] void BadFile(const std::string& path, const std::string& why) {
  throw Error(ErrorCode::kBadFile, path + ": " + why);
}

// One float little-endian.
void PutFloat(std::string& out, float f) {
  std::uint32_t u = std::bit_cast<std::uint32_t>(f);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((u >> (8 * k)) & 0xffu));
}

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

// An 8-bit RGB raster for the PNG encoder, row 0 at the top.
struct Raster {
  int width, height;
  std::vector<std::uint8_t> bytes;
  Raster(int w, int h) : width(w), height(h), bytes(static_cast<std::size_t>(w) * h * 3, 0) {}
  void Set(int x, int y, Rgb8 c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    const std::size_t at = (static_cast<std::size_t>(y) * width + x) * 3;
    bytes[at] = c.r;
    bytes[at + 1] = c.g;
    bytes[at + 2] = c.b;
  }
};

std::string EncodePngRaster(const Raster& r) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(r.width);
  png.height = static_cast<png_uint_32>(r.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  // First call measures, the second encodes (libpng's simplified memory API).
  if (png_image_write_to_memory(&png, nullptr, &size, 0, r.bytes.data(), r.width * 3, nullptr) ==
      0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(ErrorCode::kPrecondition, "cannot encode PNG: " + message);
  }
  std::string buffer(size, '\0');
  if (png_image_write_to_memory(&png, buffer.data(), &size, 0, r.bytes.data(), r.width * 3,
                                nullptr) == 0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(ErrorCode::kPrecondition, "cannot encode PNG: " + message);
  }
  buffer.resize(size);
  return buffer;
}

// The heat map's ramp: piecewise linear through these colours at equal spacing.
Rgb8 Ramp(double t) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {{{0.05, 0.05, 0.30},
                                                                   {0.00, 0.45, 0.85},
                                                                   {0.20, 0.85, 0.80},
                                                                   {0.98, 0.85, 0.15},
                                                                   {0.85, 0.10, 0.05}}};
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  const auto c = [&](int k) {
    const double v = kStops[i][k] * (1.0 - f) + kStops[i + 1][k] * f;
    return static_cast<std::uint8_t>(std::lround(v * 255.0));
  };
  return Rgb8{c(0), c(1), c(2)};
}

// Digits 0-9 of a 3x5 bitmap font, one row of 3 bits per entry (top row first, bit 2 = left).
constexpr std::array<std::array<std::uint8_t, 5>, 10> kDigits = {{{7, 5, 5, 5, 7},
                                                                  {2, 6, 2, 2, 7},
                                                                  {7, 1, 7, 4, 7},
                                                                  {7, 1, 7, 1, 7},
                                                                  {5, 5, 7, 1, 1},
                                                                  {7, 4, 7, 1, 7},
                                                                  {7, 4, 7, 5, 7},
                                                                  {7, 1, 1, 1, 1},
                                                                  {7, 5, 7, 5, 7},
                                                                  {7, 5, 7, 1, 7}}};

// Draws the decimal integer n with its top left at (x, y), each font pixel s x s.
void DrawNumber(Raster& r, int x, int y, long n, int s, Rgb8 c) {
  const std::string text = std::to_string(n);
  for (char ch : text) {
    if (ch < '0' || ch > '9') continue;
    const auto& glyph = kDigits[static_cast<std::size_t>(ch - '0')];
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col < 3; ++col) {
        if (!((glyph[static_cast<std::size_t>(row)] >> (2 - col)) & 1)) continue;
        for (int dy = 0; dy < s; ++dy) {
          for (int dx = 0; dx < s; ++dx) r.Set(x + col * s + dx, y + row * s + dy, c);
        }
      }
    }
    x += 4 * s;
  }
}

}  // namespace

RgbImage::RgbImage(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw Error(ErrorCode::kPrecondition, "RgbImage: width and height must be positive");
  }
  pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), Vec3(0.0));
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  std::vector<std::string> written;
  const auto clean = [&] {
    for (const std::string& t : written) std::remove(t.c_str());
  };
  for (const auto& [path, bytes] : files) {
    const std::string temp = path + suffix;
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (f == nullptr) {
      const int e = errno;
      clean();
      BadFile(path, std::string("cannot write: ") + std::strerror(e));
    }
    written.push_back(temp);
    const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int e = errno;
    if (std::fclose(f) != 0 || !wrote) {
      const int e2 = wrote ? errno : e;
      clean();
      BadFile(path, std::string("cannot write: ") + std::strerror(e2));
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::rename(written[i].c_str(), files[i].first.c_str()) != 0) {
      const int e = errno;
      for (std::size_t j = i; j < written.size(); ++j) std::remove(written[j].c_str());
      BadFile(files[i].first, std::string("cannot rename the finished file into place: ") +
                                  std::strerror(e) +
                                  (i > 0 ? " (the files before it in the set were written)" : ""));
    }
  }
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  WriteFilesAtomically({{path, std::string(bytes)}});
}

std::string EncodePfm(const RgbImage& image) {
  std::string out =
      "PF\n" + std::to_string(image.width()) + " " + std::to_string(image.height()) + "\n-1.0\n";
  out.reserve(out.size() + static_cast<std::size_t>(image.width()) * image.height() * 12);
  for (int row = image.height() - 1; row >= 0; --row) {
    for (int col = 0; col < image.width(); ++col) {
      const Vec3& p = image.at(col, row);
      for (int k = 0; k < 3; ++k) PutFloat(out, static_cast<float>(p[k]));
    }
  }
  return out;
}

void WritePfm(const RgbImage& image, const std::string& path) {
  WriteFileAtomically(path, EncodePfm(image));
}

RgbImage ReadPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) BadFile(path, "cannot open");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Header: three whitespace-separated tokens after "PF", then exactly one whitespace byte.
  std::size_t at = 0;
  const auto token = [&]() {
    while (at < data.size() && std::isspace(static_cast<unsigned char>(data[at]))) ++at;
    const std::size_t start = at;
    while (at < data.size() && !std::isspace(static_cast<unsigned char>(data[at]))) ++at;
    return data.substr(start, at - start);
  };
  if (token() != "PF") BadFile(path, "not a colour PFM (expected \"PF\")");
  long w = 0, h = 0;
  double scale = 0.0;
  try {
    std::size_t used = 0;
    const std::string ws = token(), hs = token(), ss = token();
    w = std::stol(ws, &used);
    if (used != ws.size()) throw std::invalid_argument(ws);
    h = std::stol(hs, &used);
    if (used != hs.size()) throw std::invalid_argument(hs);
    scale = std::stod(ss, &used);
    if (used != ss.size()) throw std::invalid_argument(ss);
  } catch (const std::exception&) {
    BadFile(path, "malformed PFM header");
  }
  if (w <= 0 || h <= 0 || w > (1L << 20) || h > (1L << 20)) BadFile(path, "bad PFM image size");
  if (!std::isfinite(scale) || scale == 0.0) BadFile(path, "bad PFM scale");
  ++at;  // the single whitespace byte after the scale
  const bool little = scale < 0.0;
  const std::size_t need = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 12;
  if (data.size() < at || data.size() - at != need) {
    BadFile(path, "PFM data has " + std::to_string(data.size() < at ? 0 : data.size() - at) +
                      " bytes, expected " + std::to_string(need));
  }
  RgbImage image(static_cast<int>(w), static_cast<int>(h));
  for (long row = h - 1; row >= 0; --row) {
    for (long col = 0; col < w; ++col) {
      Vec3& p = image.at(static_cast<int>(col), static_cast<int>(row));
      for (int k = 0; k < 3; ++k) {
        std::uint32_t u = 0;
        for (int b = 0; b < 4; ++b) {
          const std::uint32_t byte =
              static_cast<unsigned char>(data[at + static_cast<std::size_t>(b)]);
          u |= little ? byte << (8 * b) : byte << (8 * (3 - b));
        }
        at += 4;
        p[k] = static_cast<double>(std::bit_cast<float>(u));
      }
    }
  }
  return image;
}

int SrgbByte(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= 1.0) return 255;
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return static_cast<int>(std::lround(s * 255.0));
}

std::string EncodeTonemappedPng(const RgbImage& radiosity, double exposure) {
  Raster r(radiosity.width(), radiosity.height());
  const double scale = std::exp2(exposure) / std::acos(-1.0);  // L = B / pi, times 2^exposure
  for (int row = 0; row < radiosity.height(); ++row) {
    for (int col = 0; col < radiosity.width(); ++col) {
      const Vec3& b = radiosity.at(col, row);
      r.Set(col, row,
            Rgb8{static_cast<std::uint8_t>(SrgbByte(b.x * scale)),
                 static_cast<std::uint8_t>(SrgbByte(b.y * scale)),
                 static_cast<std::uint8_t>(SrgbByte(b.z * scale))});
    }
  }
  return EncodePngRaster(r);
}

std::string EncodeHeatMapPng(const std::vector<double>& values, int width, int height) {
  if (width <= 0 || height <= 0 ||
      values.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw Error(ErrorCode::kPrecondition, "WriteHeatMapPng: values do not match width x height");
  }
  double max = 0.0;
  for (double v : values) max = std::max(max, v);
  // Font scale: digits 5 s pixels high; the bar is 8 s wide, the labels right of it.
  const int s = std::max(1, height / 80);
  const long top = std::lround(max);
  const int label_width = 4 * s * static_cast<int>(std::to_string(std::max(top, 1L)).size());
  const int bar_x = width + 3 * s, bar_w = 6 * s;
  const int total_w = bar_x + bar_w + 2 * s + label_width + 2 * s;
  Raster r(total_w, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < total_w; ++x) r.Set(x, y, Rgb8{255, 255, 255});
  }
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const double v = values[static_cast<std::size_t>(row) * width + col];
      r.Set(col, row, Ramp(max > 0.0 ? v / max : 0.0));
    }
  }
  // The bar: top = max, bottom = 0, with a margin of 3 s for the labels' half heights.
  const int y0 = 3 * s, y1 = height - 3 * s;
  for (int y = y0; y < y1; ++y) {
    const double t = y1 - 1 > y0 ? static_cast<double>(y1 - 1 - y) / (y1 - 1 - y0) : 0.0;
    for (int x = bar_x; x < bar_x + bar_w; ++x) r.Set(x, y, Ramp(t));
  }
  const Rgb8 ink{0, 0, 0};
  const int lx = bar_x + bar_w + 2 * s;
  DrawNumber(r, lx, y0 - 2 * s, top, s, ink);
  DrawNumber(r, lx, (y0 + y1) / 2 - 2 * s, top / 2, s, ink);
  DrawNumber(r, lx, y1 - 3 * s, 0, s, ink);
  return EncodePngRaster(r);
}

void WriteTonemappedPng(const RgbImage& radiosity, double exposure, const std::string& path) {
  WriteFileAtomically(path, EncodeTonemappedPng(radiosity, exposure));
}

void WriteHeatMapPng(const std::vector<double>& values, int width, int height,
                     const std::string& path) {
  WriteFileAtomically(path, EncodeHeatMapPng(values, width, height));
}

}  // namespace nusselt::localpass
