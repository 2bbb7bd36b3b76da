// localpass/test/camera_test.cc — the pinhole frame against its closed form, stratified samples,
// refused cameras.
#include "nusselt/localpass/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <set>

#include "nusselt/robust/error.h"

namespace nusselt::localpass {
namespace {

scene::Camera Cam(Vec3 eye, Vec3 look, Vec3 up, double fov) {
  scene::Camera c;
  c.eye = eye;
  c.look_at = look;
  c.up = up;
  c.vertical_fov_degrees = fov;
  return c;
}

double AngleDeg(const Vec3& a, const Vec3& b) {
  return std::acos(glm::dot(glm::normalize(a), glm::normalize(b))) * 180.0 / std::acos(-1.0);
}

TEST(Camera, FrameMatchesClosedForm) {
  const PinholeCamera cam(Cam(Vec3(1, 2, 3), Vec3(1, 2, -7), Vec3(0, 5, 0), 60.0), 40, 20);
  // Centre of the image (between pixels): the view direction.
  const Ray centre = cam.Generate(20, 10, 0.0, 0.0);
  EXPECT_EQ(centre.origin, Vec3(1, 2, 3));
  EXPECT_NEAR(AngleDeg(centre.direction, Vec3(0, 0, -1)), 0.0, 1e-6);
  // Top edge of the image at the centre column: fov/2 above the axis, towards +y (up).
  const Ray top = cam.Generate(20, 0, 0.0, 0.0);
  EXPECT_NEAR(AngleDeg(top.direction, Vec3(0, 0, -1)), 30.0, 1e-9);
  EXPECT_GT(top.direction.y, 0.0);
  // Right edge: atan(tan(30 deg) * aspect 2), towards +x (w x up = -z x y = +x).
  const Ray right = cam.Generate(40, 10, 0.0, 0.0);
  EXPECT_NEAR(AngleDeg(right.direction, Vec3(0, 0, -1)),
              std::atan(std::tan(std::acos(-1.0) / 6.0) * 2.0) * 180.0 / std::acos(-1.0), 1e-9);
  EXPECT_GT(right.direction.x, 0.0);
  // The centre offset of one sample.
  const auto one = cam.SampleOffsets(3, 4, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], std::make_pair(0.5, 0.5));
}

TEST(Camera, SamplesAreStratifiedAndReproducible) {
  const PinholeCamera cam(Cam(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 45.0), 8, 8);
  for (int spp : {2, 5, 16}) {
    const auto s = cam.SampleOffsets(3, 5, spp);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(spp));
    std::set<int> xs, ys;
    for (const auto& [sx, sy] : s) {
      ASSERT_GE(sx, 0.0);
      ASSERT_LT(sx, 1.0);
      ASSERT_GE(sy, 0.0);
      ASSERT_LT(sy, 1.0);
      xs.insert(static_cast<int>(sx * spp));
      ys.insert(static_cast<int>(sy * spp));
    }
    EXPECT_EQ(xs.size(), static_cast<std::size_t>(spp)) << "one sample per column stratum";
    EXPECT_EQ(ys.size(), static_cast<std::size_t>(spp)) << "one sample per row stratum";
    EXPECT_EQ(s, cam.SampleOffsets(3, 5, spp));
    EXPECT_NE(s, cam.SampleOffsets(4, 5, spp)) << "pixels get different jitter";
  }
}

TEST(Camera, BadCamerasAreRefused) {
  const auto refused = [](const scene::Camera& c, int w, int h) {
    try {
      PinholeCamera cam(c, w, h);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kBadOption);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refused(Cam(Vec3(0), Vec3(0, 0, -1), Vec3(0), 45), 4, 4).find("up vector is zero"),
            std::string::npos);
  EXPECT_NE(refused(Cam(Vec3(0), Vec3(0, 0, -1), Vec3(0, 0, 3), 45), 4, 4).find("parallel"),
            std::string::npos);
  EXPECT_NE(refused(Cam(Vec3(1), Vec3(1), Vec3(0, 1, 0), 45), 4, 4).find("same point"),
            std::string::npos);
  EXPECT_NE(refused(Cam(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 180), 4, 4).find("field of view"),
            std::string::npos);
  EXPECT_NE(refused(Cam(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 0), 4, 4).find("field of view"),
            std::string::npos);
  EXPECT_NE(refused(Cam(Vec3(NAN), Vec3(0, 0, -1), Vec3(0, 1, 0), 45), 4, 4).find("non-finite"),
            std::string::npos);
  EXPECT_NE(refused(Cam(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 45), 0, 4).find("positive"),
            std::string::npos);
}

TEST(Camera, ParseCamera) {
  scene::Camera c;
  EXPECT_EQ(ParseCamera("1,2,3,4,5,6,0,1,0,50", &c), "");
  EXPECT_EQ(c.eye, Vec3(1, 2, 3));
  EXPECT_EQ(c.look_at, Vec3(4, 5, 6));
  EXPECT_EQ(c.up, Vec3(0, 1, 0));
  EXPECT_EQ(c.vertical_fov_degrees, 50.0);
  EXPECT_NE(ParseCamera("1,2,3", &c), "");
  EXPECT_NE(ParseCamera("1,2,3,4,5,6,0,1,0,x", &c), "");
  EXPECT_NE(ParseCamera("1,2,3,4,5,6,0,1,0,inf", &c), "");
  EXPECT_NE(ParseCamera("1,2,3,4,5,6,0,1,0,50,7", &c), "");
}

}  // namespace
}  // namespace nusselt::localpass
