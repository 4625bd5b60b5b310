// walkopt: constants and plain values of a scalar that may be a ceres::Jet.
//
// The physics templates run with T = double, ceres::Jet<double, N> and the
// nested ceres::Jet<ceres::Jet<double, N>, N> used for exact Hessians. The
// nested Jet has no constructor from double and no operator with a double,
// so `T(2.0)` and `x * 2.0` do not compile for it. Write
//
//   const T two = Constant<T>(2.0);
//   double plain = ValueOf(x);  // the value part, at any nesting depth
//
// instead. Everything below is header-only and costs nothing for double.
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
