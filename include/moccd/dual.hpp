// Forward-mode dual numbers with a fixed number of derivatives. The geometry chain (limb model,
// camera projection, Akima curve) is written once as a template on its scalar; instantiated with
// Dual<N> it yields the exact Jacobian alongside the value, with no separate derivative code to
// keep in step and no heap (the derivative vector is a fixed-size Eigen vector).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "moccd/types.hpp"

namespace moccd {

template <int N>
struct Dual {
  using Gradient = Eigen::Matrix<Real, N, 1>;

  Real v;      // value
  Gradient d;  // derivatives with respect to the N seeded inputs

  Dual() : v(0), d(Gradient::Zero()) {}
  // Implicit on purpose: a plain constant is a dual with zero derivatives.
  Dual(Real value) : v(value), d(Gradient::Zero()) {}  // NOLINT(google-explicit-constructor)
  Dual(Real value, const Gradient& gradient) : v(value), d(gradient) {}
  // The seed of input i: value with derivative 1 in slot i.
  static Dual variable(Real value, int i) {
    Dual x(value);
    x.d[i] = 1;
    return x;
  }

  Dual& operator+=(const Dual& o) { v += o.v; d += o.d; return *this; }
  Dual& operator-=(const Dual& o) { v -= o.v; d -= o.d; return *this; }
  Dual& operator*=(const Dual& o) { d = d * o.v + o.d * v; v *= o.v; return *this; }
  Dual& operator/=(const Dual& o) {
    const Real inv = 1 / o.v;
    v *= inv;
    d = (d - o.d * v) * inv;
    return *this;
  }
};

template <int N> inline Dual<N> operator-(const Dual<N>& a) { return Dual<N>(-a.v, -a.d); }
template <int N> inline Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) { return Dual<N>(a.v + b.v, a.d + b.d); }
template <int N> inline Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) { return Dual<N>(a.v - b.v, a.d - b.d); }
template <int N> inline Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  return Dual<N>(a.v * b.v, a.d * b.v + b.d * a.v);
}
template <int N> inline Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const Real inv = 1 / b.v;
  const Real q = a.v * inv;
  return Dual<N>(q, (a.d - b.d * q) * inv);
}
template <int N> inline Dual<N> operator+(const Dual<N>& a, Real b) { return Dual<N>(a.v + b, a.d); }
template <int N> inline Dual<N> operator+(Real a, const Dual<N>& b) { return Dual<N>(a + b.v, b.d); }
template <int N> inline Dual<N> operator-(const Dual<N>& a, Real b) { return Dual<N>(a.v - b, a.d); }
template <int N> inline Dual<N> operator-(Real a, const Dual<N>& b) { return Dual<N>(a - b.v, -b.d); }
template <int N> inline Dual<N> operator*(const Dual<N>& a, Real b) { return Dual<N>(a.v * b, a.d * b); }
template <int N> inline Dual<N> operator*(Real a, const Dual<N>& b) { return Dual<N>(a * b.v, b.d * a); }
template <int N> inline Dual<N> operator/(const Dual<N>& a, Real b) { return Dual<N>(a.v / b, a.d / b); }
template <int N> inline Dual<N> operator/(Real a, const Dual<N>& b) {
  const Real q = a / b.v;
  return Dual<N>(q, b.d * (-q / b.v));
}

// Comparisons look at the value only: branches follow the value, derivatives follow the branch.
template <int N> inline bool operator<(const Dual<N>& a, const Dual<N>& b) { return a.v < b.v; }
template <int N> inline bool operator>(const Dual<N>& a, const Dual<N>& b) { return a.v > b.v; }
template <int N> inline bool operator<=(const Dual<N>& a, const Dual<N>& b) { return a.v <= b.v; }
template <int N> inline bool operator>=(const Dual<N>& a, const Dual<N>& b) { return a.v >= b.v; }

template <int N> inline Dual<N> sqrt(const Dual<N>& a) {
  const Real s = std::sqrt(a.v);
  return Dual<N>(s, a.d * (0.5 / s));
}
template <int N> inline Dual<N> sin(const Dual<N>& a) { return Dual<N>(std::sin(a.v), a.d * std::cos(a.v)); }
template <int N> inline Dual<N> cos(const Dual<N>& a) { return Dual<N>(std::cos(a.v), a.d * -std::sin(a.v)); }
// |a|: at a == 0 the derivative of the positive branch is taken (the value does not care).
template <int N> inline Dual<N> abs(const Dual<N>& a) { return a.v < 0 ? -a : a; }

// The value of a scalar, whatever its type: lets templated code branch and test degeneracy.
inline Real value_of(Real x) { return x; }
template <int N> inline Real value_of(const Dual<N>& x) { return x.v; }

}  // namespace moccd

namespace Eigen {
// Lets Eigen's fixed-size matrices hold dual numbers (as Ceres does for its Jet).
template <int N>
struct NumTraits<moccd::Dual<N>> : NumTraits<moccd::Real> {
  using Real = moccd::Dual<N>;
  using NonInteger = moccd::Dual<N>;
  using Nested = moccd::Dual<N>;
  using Literal = moccd::Dual<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = N + 1,
    AddCost = N + 1,
    MulCost = 2 * N + 1,
  };
};
}  // namespace Eigen
