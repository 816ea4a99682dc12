#include <gtest/gtest.h>

#include "fathom/core/BufferPool.h"

namespace fathom {
namespace {

TEST(BufferPool, AReleasedVectorServesTheNextRequestOfItsSize) {
  auto pool = std::make_shared<BufferPool>(2);
  auto first = pool->take(1000);
  ASSERT_EQ(first->size(), 1000u);
  (*first)[7] = 42;
  const float* memory = first->data();
  first.reset();
  EXPECT_EQ(pool->kept(), 1u);
  auto other = pool->take(999);  // another size: fresh, and zero-filled
  EXPECT_NE(other->data(), memory);
  EXPECT_EQ((*other)[7], 0.f);
  auto again = pool->take(1000);
  EXPECT_EQ(again->data(), memory);
  EXPECT_EQ(pool->kept(), 0u);
  // With `first`, a recycled vector is a copy of it.
  std::vector<float> source(1000, 3.f);
  again.reset();
  auto copy = pool->take(1000, source.data());
  EXPECT_EQ(copy->data(), memory);
  EXPECT_EQ((*copy)[7], 3.f);
}

TEST(BufferPool, KeepsAtMostItsCapacityAndOutlivesNothing) {
  auto pool = std::make_shared<BufferPool>(1);
  pool->reserve(64, 3);
  EXPECT_EQ(pool->kept(), 1u);
  auto a = pool->take(64), b = pool->take(64);
  a.reset(), b.reset();
  EXPECT_EQ(pool->kept(), 1u);
  auto late = pool->take(64);
  pool.reset();  // the vector still in use is freed normally afterwards
  late.reset();
  SUCCEED();
}

}  // namespace
}  // namespace fathom
