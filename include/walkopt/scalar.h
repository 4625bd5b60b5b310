// walkopt: constants and plain values of a scalar that may be a ceres::Jet.
//
// The physics templates run with T = double, ceres::Jet<double, N> and the
// nested ceres::Jet<ceres::Jet<double, N>, N> used for exact Hessians. The
// nested Jet has no constructor from double and no operator with a double,
// so `T(2.0)` and `x * 2.0` do not compile for it. Write
//
//   const T two = Constant<T>(2.0);
//   T scaled = Scale(m, x);     // m x for a plain double m (a mass)
//   double plain = ValueOf(x);  // the value part, at any nesting depth
//
// instead. Everything below is header-only and costs nothing for double.
//
// Prefer Scale(c, x) to Constant<T>(c) * x wherever c is a plain number (a
// model parameter, a unit, a basis weight): both give the same result, but
// the product of two Jets costs a full product rule (for the nested Jet
// over N inputs about 4 N^2 multiplications and additions, most of them with
// the constant's zero derivative parts), the scaling N^2 multiplications.
#ifndef WALKOPT_SCALAR_H_
#define WALKOPT_SCALAR_H_

#include <ceres/jet.h>

namespace walkopt {

template <typename T>
struct ScalarTraits {
  static T Constant(double x) { return T(x); }
  static double Value(const T& x) { return static_cast<double>(x); }
};

template <typename T, int N>
struct ScalarTraits<ceres::Jet<T, N>> {
  static ceres::Jet<T, N> Constant(double x) {
    return ceres::Jet<T, N>(ScalarTraits<T>::Constant(x));
  }
  static double Value(const ceres::Jet<T, N>& x) {
    return ScalarTraits<T>::Value(x.a);
  }
};

// x as a T with zero derivative parts.
template <typename T>
inline T Constant(double x) {
  return ScalarTraits<T>::Constant(x);
}

// The value part of x, with every derivative part dropped.
template <typename T>
inline double ValueOf(const T& x) {
  return ScalarTraits<T>::Value(x);
}

// c x, with every derivative part of x multiplied by c too (at any nesting
// depth): Constant<T>(c) * x without the product rule.
inline double Scale(double c, double x) { return c * x; }

template <int N>
inline ceres::Jet<double, N> Scale(double c, const ceres::Jet<double, N>& x) {
  return ceres::Jet<double, N>(c * x.a, c * x.v);
}

template <typename T, int N>
inline ceres::Jet<T, N> Scale(double c, const ceres::Jet<T, N>& x) {
  return ceres::Jet<T, N>(Scale(c, x.a), x.v.unaryExpr([c](const T& part) {
    return Scale(c, part);
  }));
}

// A point or vector of the sagittal plane.
template <typename T>
struct Point2 {
  T x;
  T y;
};

// z component of the planar cross product a x b.
template <typename T>
inline T Cross(const Point2<T>& a, const Point2<T>& b) {
  return a.x * b.y - a.y * b.x;
}

template <typename T>
inline Point2<T> Difference(const Point2<T>& a, const Point2<T>& b) {
  return {a.x - b.x, a.y - b.y};
}

}  // namespace walkopt

#endif  // WALKOPT_SCALAR_H_
