// Content hashes of the wire values that share a source animation (nodes/face_values.cpp).
#include "nodes/face_values.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace fg {
namespace {

std::shared_ptr<const Animation> animation_with(double x) {
  Animation a;
  a.frame_numbers = {1, 2};
  a.frames = {Positions::Zero(4, 3), Positions::Constant(4, 3, x)};
  return std::make_shared<const Animation>(std::move(a));
}

graph::Hash128 dense_hash(std::shared_ptr<const Animation> source) {
  DenseSource d;
  d.source = std::move(source);
  d.neutral = Positions::Zero(4, 3);
  return graph::make_value<DenseSource>(std::move(d))->hash();
}

// The animation's digest is remembered per object: equal content hashes alike, other content
// (also in an object at a reused address) differently.
TEST(FaceValues, DenseSourceHashFollowsItsAnimationsContent) {
  const auto a = animation_with(1.0);
  const graph::Hash128 first = dense_hash(a);
  EXPECT_EQ(dense_hash(a), first);
  EXPECT_EQ(dense_hash(animation_with(1.0)), first);
  EXPECT_NE(dense_hash(animation_with(2.0)), first);
  for (int i = 0; i < 3; ++i) EXPECT_NE(dense_hash(animation_with(3.0 + i)), first);
}

}  // namespace
}  // namespace fg
