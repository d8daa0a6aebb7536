// Content hashes of the wire values that share a source animation (nodes/face_values.cpp).
#include "nodes/face_values.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace fg {
namespace {

Animation animation_with(double x) {
  Animation a;
  a.frame_numbers = {1, 2};
  a.frames = {Positions::Zero(4, 3), Positions::Constant(4, 3, x)};
  return a;
}

graph::Hash128 dense_hash(std::shared_ptr<const Animation> source) {
  DenseSource d;
  d.source = std::move(source);
  d.neutral = Positions::Zero(4, 3);
  return graph::make_value<DenseSource>(std::move(d))->hash();
}

// The source animation shared out of Load Animation's wire value (as a stage node keeps it) is
// hashed by that value's hash: the dense source's hash is the one its content gives, follows
// the animation's content, and does not need the frames hashed again.
TEST(FaceValues, DenseSourceHashFollowsItsAnimationsContent) {
  const graph::ValuePtr wire = graph::make_value(animation_with(1.0));
  const auto shared = graph::shared_payload<Animation>(wire);
  const graph::Hash128 first = dense_hash(shared);
  EXPECT_EQ(dense_hash(shared), first);
  EXPECT_EQ(dense_hash(std::make_shared<const Animation>(animation_with(1.0))), first);
  EXPECT_EQ(dense_hash(graph::shared_payload<Animation>(graph::make_value(animation_with(1.0)))),
            first);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(dense_hash(std::make_shared<const Animation>(animation_with(2.0 + i))), first);
    EXPECT_NE(
        dense_hash(graph::shared_payload<Animation>(graph::make_value(animation_with(2.0 + i)))),
        first);
  }
}

}  // namespace
}  // namespace fg
