// The storage of BasisSamples' tables and the surrogate analysis' values.

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

#include "hps/huge_page_buffer.hpp"

namespace hps {
namespace {

std::uintptr_t address(const double* p) { return reinterpret_cast<std::uintptr_t>(p); }

TEST(HugePageBuffer, AlignedWritableAndMovable) {
  EXPECT_EQ(HugePageBuffer().data(), nullptr);
  EXPECT_EQ(HugePageBuffer(0).size(), 0u);

  const HugePageBuffer small(10);
  ASSERT_NE(small.data(), nullptr);
  EXPECT_EQ(small.size(), 10u);
  EXPECT_EQ(address(small.data()) % 64, 0u);

  // 5 MiB and a bit: not a whole number of huge pages.
  const std::size_t n = (std::size_t{5} << 17) + 3;
  HugePageBuffer large(n);
  ASSERT_NE(large.data(), nullptr);
  EXPECT_EQ(address(large.data()) % (std::size_t{2} << 20), 0u);
  for (std::size_t i = 0; i < n; ++i) large.data()[i] = static_cast<double>(i);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += large.data()[i];
  EXPECT_EQ(sum, static_cast<double>(n) * static_cast<double>(n - 1) / 2.0);

  const double* p = large.data();
  HugePageBuffer moved(std::move(large));
  EXPECT_EQ(moved.data(), p);
  EXPECT_EQ(moved.size(), n);
  EXPECT_EQ(large.data(), nullptr);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_EQ(large.size(), 0u);
  HugePageBuffer assigned;
  assigned = std::move(moved);
  EXPECT_EQ(assigned.data(), p);
  EXPECT_EQ(assigned.data()[n - 1], static_cast<double>(n - 1));
}

}  // namespace
}  // namespace hps
