// localpass/src/camera.cc — see camera.h.
#include "nusselt/localpass/camera.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numeric>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "nusselt/robust/error.h"

namespace nusselt::localpass {
namespace {

bool Finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// SplitMix64 (Steele, Lea and Flood 2014): a bijective mix of a 64-bit counter.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A double in [0, 1) from the top 53 bits.
double Unit(std::uint64_t z) { return static_cast<double>(z >> 11) * 0x1p-53; }

std::string Text(const Vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.17g, %.17g, %.17g)", v.x, v.y, v.z);
  return buffer;
}

}  // namespace

PinholeCamera::PinholeCamera(const scene::Camera& c, int width, int height)
    : width_(width), height_(height) {
  const auto bad = [](const std::string& why) {
    throw Error(ErrorCode::kBadOption, "camera: " + why);
  };
  if (width <= 0 || height <= 0) bad("the image width and height must be positive");
  if (!Finite(c.eye) || !Finite(c.look_at) || !Finite(c.up)) bad("non-finite eye, look-at or up");
  if (!std::isfinite(c.vertical_fov_degrees) || !(c.vertical_fov_degrees > 0.0) ||
      !(c.vertical_fov_degrees < 180.0)) {
    bad("the vertical field of view must be in (0, 180) degrees, not " +
        std::to_string(c.vertical_fov_degrees));
  }
  const Vec3 view = c.look_at - c.eye;
  if (view == Vec3(0.0)) bad("the eye and the look-at point are the same point " + Text(c.eye));
  if (c.up == Vec3(0.0)) bad("the up vector is zero");
  w_ = glm::normalize(view);
  const Vec3 up = glm::normalize(c.up);
  const Vec3 right = glm::cross(w_, up);
  // |w x up| is the sine of the angle between two unit vectors.
  if (!(glm::length(right) >= 1e-9)) {
    bad("the up vector " + Text(c.up) + " is parallel to the view direction " + Text(view));
  }
  u_ = glm::normalize(right);
  v_ = glm::cross(u_, w_);
  eye_ = c.eye;
  tan_half_ = std::tan(c.vertical_fov_degrees * (std::acos(-1.0) / 360.0));
  aspect_ = static_cast<double>(width) / static_cast<double>(height);
}

Ray PinholeCamera::Generate(int col, int row, double sx, double sy) const {
  const double px = (2.0 * (col + sx) / width_ - 1.0) * tan_half_ * aspect_;
  const double py = (1.0 - 2.0 * (row + sy) / height_) * tan_half_;
  return Ray{eye_, w_ + px * u_ + py * v_};
}

std::vector<std::pair<double, double>> PinholeCamera::SampleOffsets(int col, int row,
                                                                    int spp) const {
  std::vector<std::pair<double, double>> out;
  if (spp <= 1) {
    out.emplace_back(0.5, 0.5);
    return out;
  }
  const std::uint64_t pixel = static_cast<std::uint64_t>(row) * static_cast<std::uint64_t>(width_) +
                              static_cast<std::uint64_t>(col);
  const std::uint64_t seed = Mix(pixel * 0x100000001b3ULL + static_cast<std::uint64_t>(spp));
  // Fisher–Yates with the hash as the random source.
  std::vector<int> perm(static_cast<std::size_t>(spp));
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = spp - 1; i > 0; --i) {
    const std::uint64_t z = Mix(seed ^ (0x5bd1e995ULL * static_cast<std::uint64_t>(i)));
    const int j = static_cast<int>(z % static_cast<std::uint64_t>(i + 1));
    std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]);
  }
  const double n = spp;
  for (int i = 0; i < spp; ++i) {
    const std::uint64_t zx = Mix(seed + 2 * static_cast<std::uint64_t>(i) + 1);
    const std::uint64_t zy = Mix(seed + 2 * static_cast<std::uint64_t>(i) + 2);
    out.emplace_back((i + Unit(zx)) / n, (perm[static_cast<std::size_t>(i)] + Unit(zy)) / n);
  }
  return out;
}

std::string ParseCamera(const std::string& text, scene::Camera* out) {
  double v[10];
  std::size_t at = 0;
  for (int k = 0; k < 10; ++k) {
    const std::size_t end = k < 9 ? text.find(',', at) : text.size();
    if (end == std::string::npos) {
      return "'" + text + "': expected ten numbers ex,ey,ez,lx,ly,lz,ux,uy,uz,fov";
    }
    const std::string_view tok(text.data() + at, end - at);
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v[k]);
    if (tok.empty() || ec != std::errc() || ptr != tok.data() + tok.size()) {
      return "'" + text + "': '" + std::string(tok) + "' is not a number";
    }
    if (!std::isfinite(v[k])) return "'" + text + "': '" + std::string(tok) + "' is not finite";
    at = end + 1;
  }
  scene::Camera c;
  c.eye = Vec3(v[0], v[1], v[2]);
  c.look_at = Vec3(v[3], v[4], v[5]);
  c.up = Vec3(v[6], v[7], v[8]);
  c.vertical_fov_degrees = v[9];
  *out = c;
  return {};
}

}  // namespace nusselt::localpass
