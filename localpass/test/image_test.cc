// localpass/test/image_test.cc — PFM bytes against the format's definition, round trips, the
// sRGB curve's closed form, PNGs that libpng reads back, atomic writes.
#include "nusselt/localpass/image.h"

#include <gtest/gtest.h>
#include <png.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "nusselt/robust/error.h"
#include "test_files.h"

namespace nusselt::localpass {
namespace {

using scene::test_util::TempDir;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

float FloatAt(const std::string& bytes, std::size_t at) {
  std::uint32_t u = 0;
  for (int b = 0; b < 4; ++b)
    u |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + b])) << (8 * b);
  return std::bit_cast<float>(u);
}

TEST(Image, PfmLayoutIsLittleEndianBottomRowFirst) {
  RgbImage im(3, 2);
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 3; ++col) im.at(col, row) = Vec3(col, row, 0.1 * (col + 10 * row));
  }
  const std::string b = EncodePfm(im);
  const std::string header = "PF\n3 2\n-1.0\n";
  ASSERT_EQ(b.substr(0, header.size()), header);
  ASSERT_EQ(b.size(), header.size() + 3 * 2 * 12);
  // First stored pixel: (col 0, row 1), the bottom row of the image.
  EXPECT_EQ(FloatAt(b, header.size()), 0.0f);
  EXPECT_EQ(FloatAt(b, header.size() + 4), 1.0f);
  EXPECT_EQ(FloatAt(b, header.size() + 8), static_cast<float>(1.0));
  // Last stored pixel: (col 2, row 0).
  EXPECT_EQ(FloatAt(b, b.size() - 12), 2.0f);
  EXPECT_EQ(FloatAt(b, b.size() - 8), 0.0f);
  EXPECT_EQ(FloatAt(b, b.size() - 4), static_cast<float>(0.2));
}

TEST(Image, PfmRoundTripAndBigEndian) {
  TempDir dir;
  RgbImage im(5, 4);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 5; ++col) im.at(col, row) = Vec3(col * 0.3, row * 1e-3, 1e10);
  }
  WritePfm(im, dir.Path("a.pfm"));
  const RgbImage back = ReadPfm(dir.Path("a.pfm"));
  ASSERT_EQ(back.width(), 5);
  ASSERT_EQ(back.height(), 4);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 5; ++col) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(back.at(col, row)[k],
                  static_cast<double>(static_cast<float>(im.at(col, row)[k])));
      }
    }
  }
  // The same data big-endian (positive scale) reads back the same.
  std::string le = Slurp(dir.Path("a.pfm"));
  const std::string header = "PF\n5 4\n-1.0\n";
  std::string be = "PF\n5 4\n1.0\n";
  for (std::size_t at = header.size(); at < le.size(); at += 4) {
    for (int b = 3; b >= 0; --b) be.push_back(le[at + static_cast<std::size_t>(b)]);
  }
  dir.Write("b.pfm", be);
  const RgbImage bb = ReadPfm(dir.Path("b.pfm"));
  EXPECT_EQ(bb.at(4, 3), back.at(4, 3));
  EXPECT_EQ(bb.at(0, 0), back.at(0, 0));
}

TEST(Image, BadPfmFiles) {
  TempDir dir;
  const auto message = [&](const std::string& text) {
    const std::string p = dir.Write("x.pfm", text);
    try {
      ReadPfm(p);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kBadFile);
      return std::string(e.what());
    }
    return std::string("read");
  };
  EXPECT_NE(message("P6\n1 1\n255\nabc").find("not a colour PFM"), std::string::npos);
  EXPECT_NE(message("PF\n2 x\n-1\n").find("malformed"), std::string::npos);
  EXPECT_NE(message("PF\n2 1\n-1\n" + std::string(23, 'a')).find("expected 24"), std::string::npos);
  EXPECT_NE(message("PF\n0 1\n-1\n").find("size"), std::string::npos);
  EXPECT_NE(message("PF\n1 1\n0\n" + std::string(12, 'a')).find("scale"), std::string::npos);
  EXPECT_THROW(ReadPfm(dir.Path("missing.pfm")), Error);
}

TEST(Image, SrgbCurve) {
  EXPECT_EQ(SrgbByte(0.0), 0);
  EXPECT_EQ(SrgbByte(-1.0), 0);
  EXPECT_EQ(SrgbByte(NAN), 0);
  EXPECT_EQ(SrgbByte(1.0), 255);
  EXPECT_EQ(SrgbByte(7.0), 255);
  // IEC 61966-2-1: 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354 -> 187.5 -> 188.
  EXPECT_EQ(SrgbByte(0.5), 188);
  // Linear segment: 12.92 * 0.002 * 255 = 6.59 -> 7.
  EXPECT_EQ(SrgbByte(0.002), 7);
}

// Reads a PNG back with libpng; returns its size and RGB bytes.
bool ReadPng(const std::string& path, int* w, int* h, std::vector<std::uint8_t>* rgb) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return false;
  png.format = PNG_FORMAT_RGB;
  rgb->resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, rgb->data(), 0, nullptr)) return false;
  *w = static_cast<int>(png.width);
  *h = static_cast<int>(png.height);
  return true;
}

TEST(Image, TonemappedPngReadsBack) {
  TempDir dir;
  RgbImage im(4, 3);
  // B = pi * 0.5 gives L = 0.5 at exposure 0 (sRGB 188); exposure 1 doubles it (255).
  im.at(1, 2) = Vec3(std::acos(-1.0) * 0.5, 0.0, std::acos(-1.0) * 0.25);
  WriteTonemappedPng(im, 0.0, dir.Path("t.png"));
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  ASSERT_TRUE(ReadPng(dir.Path("t.png"), &w, &h, &rgb));
  ASSERT_EQ(w, 4);
  ASSERT_EQ(h, 3);
  const std::size_t at = (2 * 4 + 1) * 3;
  EXPECT_EQ(rgb[at], 188);
  EXPECT_EQ(rgb[at + 1], 0);
  EXPECT_EQ(rgb[at + 2], SrgbByte(0.25));
  EXPECT_EQ(rgb[0], 0);
  WriteTonemappedPng(im, 1.0, dir.Path("t1.png"));
  ASSERT_TRUE(ReadPng(dir.Path("t1.png"), &w, &h, &rgb));
  EXPECT_EQ(rgb[at], 255);
  EXPECT_EQ(rgb[at + 2], 188);
}

TEST(Image, HeatMapHasTheImageAndABar) {
  TempDir dir;
  std::vector<double> v(20 * 10, 0.0);
  v[5] = 100.0;
  WriteHeatMapPng(v, 20, 10, dir.Path("h.png"));
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  ASSERT_TRUE(ReadPng(dir.Path("h.png"), &w, &h, &rgb));
  EXPECT_EQ(h, 10);
  EXPECT_GT(w, 20) << "a colour bar right of the image";
  // The maximum and zero get the ramp's two ends: different colours.
  EXPECT_NE(std::memcmp(&rgb[5 * 3], &rgb[0], 3), 0);
  EXPECT_THROW(WriteHeatMapPng(v, 19, 10, dir.Path("bad.png")), Error);
}

TEST(Image, AtomicWriteLeavesNothingOnError) {
  TempDir dir;
  const std::string missing = dir.Path("no-such-folder/x.pfm");
  try {
    WritePfm(RgbImage(1, 1), missing);
    FAIL() << "wrote into a missing folder";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadFile);
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  WriteFileAtomically(dir.Path("y.txt"), "hello");
  EXPECT_EQ(Slurp(dir.Path("y.txt")), "hello");
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.Path(""))) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u) << "no temporary file left beside the result";
}

}  // namespace
}  // namespace nusselt::localpass
