// Force-torque records (kernels/simd/records.hpp): the vector transposes put every lane where
// the scalar code does, and the record sums round as the scalar sums of each component,
// signed zeros included (IEEE 754: a - b is a + (-b) exactly). Exact comparisons: the code
// only moves and adds values.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "kernels/simd/ops.hpp"
#include "kernels/simd/records.hpp"

namespace pollen {
namespace {

using simd::Batch;
constexpr std::size_t W = simd::kWidth;
constexpr std::size_t R = simd::kRecord;

double value(std::size_t lane, std::size_t component) {
  return double(lane + 1) * 10.0 + double(component) + 0.125;  // distinct in every slot
}

TEST(Records, VectorStoreAndLoadPutEachLaneWhereTheScalarCodeDoes) {
  alignas(64) double lanes[R][W];
  for (std::size_t c = 0; c < R; ++c)
    for (std::size_t k = 0; k < W; ++k) lanes[c][k] = value(k, c);
  const auto column = [&](std::size_t c) { return Batch::load_aligned(lanes[c]); };
  const Vec3<Batch> a{column(0), column(1), column(2)}, b{column(3), column(4), column(5)};
  // A guard element after the W records must stay untouched.
  std::vector<double> vector_out(W * R + 1, -1.0), scalar_out(W * R + 1, -1.0);
  simd::store_records(vector_out.data(), a, b);
  for (std::size_t k = 0; k < W; ++k)
    simd::store_records(scalar_out.data() + R * k,
                        Vec3<double>{lanes[0][k], lanes[1][k], lanes[2][k]},
                        Vec3<double>{lanes[3][k], lanes[4][k], lanes[5][k]});
  EXPECT_EQ(vector_out, scalar_out);
  EXPECT_EQ(vector_out[W * R], -1.0);

  Vec3<Batch> a2, b2;
  simd::load_records(vector_out.data(), a2, b2);
  const Batch* back[R] = {&a2.x, &a2.y, &a2.z, &b2.x, &b2.y, &b2.z};
  for (std::size_t c = 0; c < R; ++c) {
    alignas(64) double got[W];
    back[c]->store_aligned(got);
    for (std::size_t k = 0; k < W; ++k) EXPECT_EQ(got[k], lanes[c][k]) << c << " " << k;
  }
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

TEST(Records, SumsRoundAsTheScalarSumsWithSignedZeros) {
  // The owner's running sum a += own, the partner's other += -own (force) and += own
  // (torque, equal radii), against the scalar spelling of the same sums: other - own, +0 and
  // -0 both ways, and values that round.
  const double cases[][2] = {{0.0, 0.0},   {-0.0, 0.0},  {0.0, -0.0}, {-0.0, -0.0},
                             {1.0, 1e-17}, {1e-17, 1.0}, {3.0, -3.0}, {-2.5, 0.1}};
  for (const auto& [acc, own] : cases) {
    const double r[R] = {own, -own, own, own, -own, own};
    const double start[R] = {acc, acc, -acc, acc, -acc, acc};
    simd::Record a = simd::Record::load(start);
    a += simd::Record::load(r);
    simd::Record other = simd::Record::load(start);
    other += simd::Record::load(r).with_a_negated();
    double a_out[R], other_out[R];
    a.store(a_out);
    other.store(other_out);
    for (std::size_t c = 0; c < R; ++c) {
      EXPECT_EQ(bits(a_out[c]), bits(start[c] + r[c])) << acc << " " << own << " " << c;
      const double expected = c < 3 ? start[c] - r[c] : start[c] + r[c];
      EXPECT_EQ(bits(other_out[c]), bits(expected)) << acc << " " << own << " " << c;
    }
    const std::uint64_t any = bits(a_out[0]) | bits(a_out[1]) | bits(a_out[2]) | bits(a_out[3]) |
                              bits(a_out[4]) | bits(a_out[5]);
    EXPECT_EQ(a.any_bits(), any != 0) << acc << " " << own;
  }
}

}  // namespace
}  // namespace pollen
