// row Sigma row^T for a 1 x 9 row and a 9 x 9 matrix, bit for bit what Eigen computes for the
// expression row * cov * row.transpose(), without the run-time matrix-vector kernel Eigen calls
// for it (a 9 x 9 product counts as large there), whose dispatch and loop set-up cost more than
// its 90 multiplications. The MOCCD evaluates it for every sample point in every iteration.
//
// Eigen's kernel (GeneralMatrixVector.h, the row-major case, on the transposed product) computes
// each t_i = sum_j cov(j, i) row_j as one packet accumulator over the full packets of column i
// (pmadd, which is a fused multiply-add where the target has one), reduced across its lanes,
// then the remaining coefficients one by one; then t row^T is a vectorised reduction (Redux.h)
// that sums the packet products as a balanced tree, reduces the lanes and adds the remainder.
// Both are reproduced here with Eigen's own packet functions, for two-lane packets (SSE2,
// NEON); tests/core/test_quadratic_form.cpp checks the identity on random inputs.
#pragma once

#include <Eigen/Core>

#include "moccd/types.hpp"

namespace moccd {

inline Real quadratic_form(const Row9& row, const PhiCov& cov) {
  using Traits = Eigen::internal::packet_traits<Real>;
  using Packet = Traits::type;
  constexpr int kLanes = Traits::size;
  static_assert(kLanes == 2 && !Traits::HasHalfPacket,
                "the order below is that of two-lane packets without half packets");
  namespace ei = Eigen::internal;
  const Real* r = row.data();
  alignas(16) Real t[kPhiDim];
  for (int i = 0; i < kPhiDim; ++i) {
    const Real* column = cov.data() + i * kPhiDim;
    Packet c = ei::pset1<Packet>(Real(0));
    int j = 0;
    for (; j + kLanes <= kPhiDim; j += kLanes) {
      c = ei::pmadd(ei::ploadu<Packet>(column + j), ei::ploadu<Packet>(r + j), c);
    }
    Real cc = ei::predux(c);
    for (; j < kPhiDim; ++j) cc += column[j] * r[j];
    t[i] = Real(0) + cc;  // the kernel adds to a zeroed destination
  }
  const Packet p0 = ei::pmul(ei::pload<Packet>(t + 0), ei::ploadu<Packet>(r + 0));
  const Packet p1 = ei::pmul(ei::pload<Packet>(t + 2), ei::ploadu<Packet>(r + 2));
  const Packet p2 = ei::pmul(ei::pload<Packet>(t + 4), ei::ploadu<Packet>(r + 4));
  const Packet p3 = ei::pmul(ei::pload<Packet>(t + 6), ei::ploadu<Packet>(r + 6));
  const Real lanes = ei::predux(ei::padd(ei::padd(p0, p1), ei::padd(p2, p3)));
  return lanes + t[8] * r[8];
}

}  // namespace moccd
