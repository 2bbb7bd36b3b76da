// hemisphere/test/face_decomposition_test.cc — convex pieces of scene faces: exact classification,
// pieces that are convex, keep the face's orientation, tile it (same area, every interior edge
// shared by two pieces in opposite directions, the boundary kept), and errors for non-simple
// faces.
#include "nusselt/hemisphere/face_decomposition.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>

#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

// Vector area (half the Newell normal) of a closed polygon.
Vec3 VectorArea(const std::vector<Vec3>& v) {
  Vec3 s(0.0);
  for (std::size_t i = 1; i + 1 < v.size(); ++i) s += glm::cross(v[i] - v[0], v[i + 1] - v[0]);
  return 0.5 * s;
}

// Directed edges of the pieces minus the face's own boundary edges must cancel in pairs.
void ExpectTiling(const std::vector<Vec3>& face, const std::vector<std::vector<Vec3>>& pieces) {
  const auto key = [](const Vec3& a, const Vec3& b) {
    return std::make_pair(std::make_tuple(a.x, a.y, a.z), std::make_tuple(b.x, b.y, b.z));
  };
  std::map<decltype(key(face[0], face[0])), int> count;
  for (const auto& p : pieces) {
    for (std::size_t i = 0; i < p.size(); ++i) ++count[key(p[i], p[(i + 1) % p.size()])];
  }
  for (std::size_t i = 0; i < face.size(); ++i) --count[key(face[i], face[(i + 1) % face.size()])];
  for (auto& [e, c] : count) {
    if (c == 0) continue;
    const auto reverse = std::make_pair(e.second, e.first);
    ASSERT_TRUE(count.count(reverse)) << "unmatched edge";
    EXPECT_EQ(c, count[reverse]) << "edge not shared by two pieces";
  }
  Vec3 total(0.0);
  for (const auto& p : pieces) {
    EXPECT_TRUE(AnalyzeFace(p).convex) << "piece not convex";
    const Vec3 a = VectorArea(p);
    EXPECT_GE(glm::dot(a, VectorArea(face)), 0.0) << "piece flipped";
    total += a;
  }
  const Vec3 fa = VectorArea(face);
  EXPECT_NEAR(glm::length(total - fa), 0.0, 1e-12 * glm::length(fa));
}

TEST(FaceDecomposition, ConvexFacesStayWhole) {
  const std::vector<Vec3> tri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec3> quad{{0, 0, 1}, {2, 0, 1}, {2, 1, 1}, {0, 1, 1}};
  const std::vector<Vec3> with_collinear{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  const std::vector<Vec3> repeated{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}};
  for (const auto* f : {&tri, &quad, &with_collinear}) {
    const FaceShape s = AnalyzeFace(*f);
    EXPECT_TRUE(s.planar && s.convex && !s.degenerate);
    const auto pieces = ConvexPieces(*f);
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_EQ(pieces[0], *f);
  }
  const auto pieces = ConvexPieces(repeated);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 3u);
}

TEST(FaceDecomposition, DegenerateFacesHaveNoPieces) {
  EXPECT_TRUE(AnalyzeFace(std::vector<Vec3>{{0, 0, 0}, {1, 1, 1}}).degenerate);
  EXPECT_TRUE(ConvexPieces(std::vector<Vec3>{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).empty());
  EXPECT_TRUE(ConvexPieces(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}}).empty());
  EXPECT_TRUE(TriangulateFace(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}).empty());
}

TEST(FaceDecomposition, NonConvexPlanarFacesAreMergedIntoConvexPieces) {
  // An L in a tilted plane (x + y + z = 3 with integer coordinates: exactly planar).
  const std::vector<std::pair<double, double>> l2{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::vector<Vec3> l;
  for (const auto& [x, y] : l2) l.push_back(Vec3(x, y, 3.0 - x - y));
  const FaceShape s = AnalyzeFace(l);
  EXPECT_TRUE(s.planar && !s.convex);
  const auto pieces = ConvexPieces(l);
  EXPECT_EQ(pieces.size(), 2u);
  ExpectTiling(l, pieces);
  EXPECT_EQ(TriangulateFace(l).size(), 4u);
}

TEST(FaceDecomposition, RandomStarPolygons) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> r(0.3, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 3 + trial % 30;
    std::vector<Vec3> f;
    for (int i = 0; i < m; ++i) {
      const double t = 2 * std::numbers::pi * (i + 0.5 * r(g) - 0.15) / m;
      const double rad = r(g);
      // Exactly planar in the plane y = 0.5, front side facing -y (counter-clockwise from -y).
      f.push_back(Vec3(rad * std::cos(t), 0.5, -rad * std::sin(t)));
    }
    if (trial % 2) {  // reversed: front side +y
      std::reverse(f.begin(), f.end());
    }
    const auto pieces = ConvexPieces(f);
    ASSERT_FALSE(pieces.empty()) << trial;
    ExpectTiling(f, pieces);
  }
}

TEST(FaceDecomposition, NonPlanarFacesBecomeTriangles) {
  // Cornell's left wall (non-planar by 0.005).
  const std::vector<Vec3> wall{
      {-1.01, 0.00, 0.99}, {-0.99, 0.00, -1.04}, {-1.02, 1.99, -1.04}, {-1.02, 1.99, 0.99}};
  EXPECT_FALSE(AnalyzeFace(wall).planar);
  const auto pieces = ConvexPieces(wall);
  EXPECT_EQ(pieces.size(), 2u);
  for (const auto& p : pieces) EXPECT_EQ(p.size(), 3u);
  ExpectTiling(wall, pieces);
  // A vertex that is straight on in the projection but off the line in 3D keeps its sliver.
  const std::vector<Vec3> fold{{0, 0, 0}, {1, 0, 1e-7}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  const auto fp = ConvexPieces(fold);
  ExpectTiling(fold, fp);
}

TEST(FaceDecomposition, NonSimpleFacesAreErrors) {
  const std::vector<Vec3> bowtie{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(ConvexPieces(bowtie), Error);
  // A square traversed twice.
  const std::vector<Vec3> twice{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_THROW(ConvexPieces(twice), Error);
  const std::vector<Vec3> pentagram{
      {1, 0, 0}, {-0.809, -0.588, 0}, {0.309, 0.951, 0}, {0.309, -0.951, 0}, {-0.809, 0.588, 0}};
  try {
    ConvexPieces(pentagram);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDegenerateInput);
  }
  const std::vector<Vec3> nan{{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
  try {
    ConvexPieces(nan);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNonFiniteInput);
  }
}

}  // namespace
}  // namespace nusselt::hemisphere
