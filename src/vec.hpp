// Small fixed-size vector for particle coordinates; dimension is a template
// parameter so 2D and 3D share every code path.
#pragma once
#include <array>
#include <cmath>

namespace granflow {

template <int D>
struct Vec {
  std::array<double, D> c{};

  double& operator[](int a) { return c[a]; }
  double operator[](int a) const { return c[a]; }

  Vec& operator+=(const Vec& o) {
    for (int a = 0; a < D; ++a) c[a] += o.c[a];
    return *this;
  }
  Vec& operator-=(const Vec& o) {
    for (int a = 0; a < D; ++a) c[a] -= o.c[a];
    return *this;
  }
  Vec& operator*=(double s) {
    for (int a = 0; a < D; ++a) c[a] *= s;
    return *this;
  }
  friend Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend Vec operator*(Vec a, double s) { return a *= s; }
  friend Vec operator*(double s, Vec a) { return a *= s; }
  friend Vec operator-(Vec a) {
    for (int k = 0; k < D; ++k) a.c[k] = -a.c[k];
    return a;
  }
  friend bool operator==(const Vec&, const Vec&) = default;
};

template <int D>
inline double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0;
  for (int k = 0; k < D; ++k) s += a[k] * b[k];
  return s;
}

template <int D>
inline double norm2(const Vec<D>& a) {
  return dot(a, a);
}

}  // namespace granflow
