// The Lees-Edwards box: a cube (square) of side L whose periodic images
// across the y boundary are shifted by the offset delta along x. Lattice
// vectors (rows): a1 = (L,0,0), a2 = (delta,L,0), a3 = (0,0,L). Every image
// rule (minimum image, wrap, image velocity) lives here.
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "vec.hpp"

namespace granflow {

template <int D>
using Image = std::array<int, D>;

// An offset folded into [-L/2, L/2): LAMMPS's "flip"; the lattice is unchanged.
inline double folded_offset(double offset, double L) { return offset - L * std::floor(offset / L + 0.5); }

template <int D>
struct Box {
  double L = 1;       // side length
  double offset = 0;  // Lees-Edwards offset delta; kept continuous between pair-list builds

  double volume() const { return std::pow(L, D); }

  double wrapped_offset() const { return folded_offset(offset, L); }

  // Lattice vector m (0 = x, 1 = y, 2 = z).
  Vec<D> lattice_vector(int m) const {
    Vec<D> a;
    a[m] = L;
    if (m == 1) a[0] = offset;
    return a;
  }

  // n1 a1 + n2 a2 (+ n3 a3).
  Vec<D> shift(const Image<D>& n) const {
    Vec<D> s;
    for (int a = 0; a < D; ++a) s[a] = n[a] * L;
    s[0] += n[1] * offset;
    return s;
  }

  // Fractional coordinates s with r = sum_m s_m a_m.
  Vec<D> fractional(const Vec<D>& r) const {
    Vec<D> s;
    s[1] = r[1] / L;
    s[0] = (r[0] - offset * s[1]) / L;
    if constexpr (D == 3) s[2] = r[2] / L;
    return s;
  }

  // Image of a separation reduced along y first, then x (and z): the
  // nearest image for any separation shorter than half the face distance.
  // Returns the reduced vector; `image` receives n with dr_out = dr - shift(n).
  Vec<D> minimum_image(Vec<D> dr, Image<D>* image = nullptr) const {
    Image<D> n{};
    n[1] = static_cast<int>(std::nearbyint(dr[1] / L));
    dr[1] -= n[1] * L;
    dr[0] -= n[1] * offset;
    n[0] = static_cast<int>(std::nearbyint(dr[0] / L));
    dr[0] -= n[0] * L;
    if constexpr (D == 3) {
      n[2] = static_cast<int>(std::nearbyint(dr[2] / L));
      dr[2] -= n[2] * L;
    }
    if (image) *image = n;
    return dr;
  }

  // Maps r into the primary cell: fractional coordinates in [0, 1), as
  // fractional() computes them. Lattice vectors are subtracted y first (it
  // moves x by the offset); a coordinate that round-off leaves a few ulps
  // outside is put exactly on the lower face.
  Vec<D> wrap(Vec<D> r) const {
    for (int m : {1, 0, 2}) {
      if (m >= D) continue;
      Image<D> n{};
      n[m] = static_cast<int>(std::floor(fractional(r)[m]));
      r -= shift(n);
      for (int pass = 0; pass < 2; ++pass) {
        const double t = fractional(r)[m];
        if (t >= 1.0) {
          n[m] = 1;
          r -= shift(n);
        } else if (t < 0.0) {
          n[m] = -1;
          r -= shift(n);
        }
      }
      const double t = fractional(r)[m];
      if (!(t >= 0.0 && t < 1.0)) {  // still out by round-off: onto the face
        if (m == 0)
          r[0] = offset * (r[1] / L);
        else
          r[m] = 0.0;
      }
    }
    return r;
  }

  // Extra streaming velocity of image n under shear rate gammadot.
  Vec<D> image_velocity(const Image<D>& n, double gammadot) const {
    Vec<D> v;
    v[0] = n[1] * gammadot * L;
    return v;
  }

  // Distance between opposite faces of the cell along lattice direction m.
  double face_distance(int m) const {
    if (m == 0) return L / std::sqrt(1.0 + (offset / L) * (offset / L));
    return L;
  }

  // Reciprocal lattice b_m with a_m . b_n = 2 pi delta_mn.
  Vec<D> reciprocal_vector(int m) const {
    const double k = 2.0 * M_PI / L;
    Vec<D> b;
    b[m] = k;
    if (m == 0) b[1] = -k * offset / L;
    return b;
  }

  // Edges matrix (rows = lattice vectors), the H5MD box convention.
  std::vector<double> edges() const {
    std::vector<double> e(D * D, 0.0);
    for (int m = 0; m < D; ++m) {
      const Vec<D> a = lattice_vector(m);
      for (int b = 0; b < D; ++b) e[m * D + b] = a[b];
    }
    return e;
  }
};

}  // namespace granflow
