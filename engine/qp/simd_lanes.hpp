#pragma once
// Doubles in vector registers, for the QP's dense kernels that run as SIMD
// clones (schur_complement.cpp, dense_product.cpp; internal). A file that
// uses them is compiled with -ffp-contract=off, so that no clone fuses a
// multiply and an add and every clone gives the same bits.

#include <Eigen/Core>

#include <type_traits>

namespace hps::qp::detail {

// Rows doubles as one vector (GCC's and Clang's vector extension). Each lane
// computes what the scalar code would, so the result does not depend on how
// many lanes a register holds: two with SSE2 (the compiler splits wider
// vectors), four with AVX2, eight with AVX-512 (HPS_SIMD_CLONES).
// (Spelled out per width: GCC drops a vector_size attribute whose size
// depends on a template parameter in an alias template.)
using Lanes2 = double __attribute__((vector_size(2 * sizeof(double))));
using Lanes4 = double __attribute__((vector_size(4 * sizeof(double))));
using Lanes8 = double __attribute__((vector_size(8 * sizeof(double))));
// The same at a double's alignment, to read and write anywhere in a column
// (GCC and Clang let a vector of doubles alias doubles).
using UnalignedLanes2 = double __attribute__((vector_size(2 * sizeof(double)), aligned(alignof(double))));
using UnalignedLanes4 = double __attribute__((vector_size(4 * sizeof(double)), aligned(alignof(double))));
using UnalignedLanes8 = double __attribute__((vector_size(8 * sizeof(double)), aligned(alignof(double))));

template <int Rows>
struct VectorOf;
template <>
struct VectorOf<2> {
  using Type = Lanes2;
  using Unaligned = UnalignedLanes2;
};
template <>
struct VectorOf<4> {
  using Type = Lanes4;
  using Unaligned = UnalignedLanes4;
};
template <>
struct VectorOf<8> {
  using Type = Lanes8;
  using Unaligned = UnalignedLanes8;
};
template <int Rows>
using Lanes = typename VectorOf<Rows>::Type;
template <int Rows>
using UnalignedLanes = typename VectorOf<Rows>::Unaligned;

template <int Rows>
[[gnu::always_inline]] inline const UnalignedLanes<Rows>& lanes(const double* p) {
  return *reinterpret_cast<const UnalignedLanes<Rows>*>(p);
}

template <int Rows>
[[gnu::always_inline]] inline UnalignedLanes<Rows>& lanes(double* p) {
  return *reinterpret_cast<UnalignedLanes<Rows>*>(p);
}

// Rows i, i+1, … of an m-row column in tiles of eight, then at most one of
// four and one of two: calls tile(std::integral_constant<int, rows>{}, row)
// for each and returns the first row left over (m − 1 when m − i is odd,
// else m).
template <class Tile>
[[gnu::always_inline]] inline int by_tiles(int i, int m, Tile&& tile) {
  for (; i + 7 < m; i += 8) tile(std::integral_constant<int, 8>{}, i);
  if (i + 3 < m) tile(std::integral_constant<int, 4>{}, i), i += 4;
  if (i + 1 < m) tile(std::integral_constant<int, 2>{}, i), i += 2;
  return i;
}

}  // namespace hps::qp::detail
