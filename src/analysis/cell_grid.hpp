// Cell list for neighbour searches of any reach in the Lees-Edwards box.
//
// Cells are slabs in fractional coordinates, sized from the face distances,
// and the stencil reaches as many cells as the search radius needs in each
// lattice direction, so every periodic image within `reach` is visited once
// (also when the stencil is wider than the grid, or the reach exceeds half a
// face distance). Stencil cells that cannot hold a point within reach
// (centre distance minus the cell diagonal, or minus the cell pair's extent
// along the line of centres) are left out.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "box.hpp"

namespace granflow::analysis {

template <int D>
class CellGrid {
 public:
  // cells_per_reach > 1 makes smaller cells (fewer wasted distance checks
  // for long reaches, more cells to visit).
  CellGrid(const Box<D>& box, const std::vector<Vec<D>>& position, double reach, int cells_per_reach = 1)
      : box_(box), reach_(reach) {
    if (!(reach > 0)) throw std::invalid_argument("CellGrid: reach must be positive");
    for (int m = 0; m < D; ++m) {
      const double face = box.face_distance(m);
      nc_[m] = std::max(1, int(face / (reach / cells_per_reach)));
      span_[m] = int(std::floor(reach * nc_[m] / face)) + 1;
    }
    bin(position);
    make_stencil();
  }

  int cell_count() const { return int(start_.size()) - 1; }
  const Image<D>& cells_per_axis() const { return nc_; }
  int cell_of(std::size_t i) const { return cell_[i]; }
  // Particles of cell c, as a range into order().
  std::uint32_t begin(int c) const { return start_[c]; }
  std::uint32_t end(int c) const { return start_[c + 1]; }
  const std::vector<std::uint32_t>& order() const { return order_; }

  // Calls f(cell b, lattice shift of b's image) for every stencil cell of
  // cell a. half = true keeps only the offsets after 0 in lexicographic
  // order and leaves out a itself: with the pairs inside a (j > i) that
  // visits each pair and image once.
  template <class F>
  void for_each_stencil_cell(int a, bool half, F&& f) const {
    Image<D> k;
    for (int m = 0, c = a; m < D; ++m) {
      k[m] = c % nc_[m];
      c /= nc_[m];
    }
    for (const Image<D>& o : half ? half_ : full_) {
      Image<D> n{};
      int b = 0, scale = 1;
      for (int m = 0; m < D; ++m) {
        const int q = k[m] + o[m];
        n[m] = q >= 0 ? q / nc_[m] : -((-q + nc_[m] - 1) / nc_[m]);
        b += (q - n[m] * nc_[m]) * scale;
        scale *= nc_[m];
      }
      f(b, box_.shift(n));
    }
  }

  // Calls f(j, dr) with dr = r_i - (image of r_j) for every particle j
  // (itself included, at dr = 0) whose image lies within reach of r_i.
  template <class F>
  void for_each_neighbour(const std::vector<Vec<D>>& position, std::size_t i, F&& f) const {
    const Vec<D> ri = position[i];
    const double r2max = reach_ * reach_;
    for_each_stencil_cell(cell_[i], false, [&](int b, const Vec<D>& shift) {
      const Vec<D> rs = ri - shift;
      for (std::uint32_t q = start_[b]; q < start_[b + 1]; ++q) {
        const std::uint32_t j = order_[q];
        const Vec<D> dr = rs - position[j];
        if (norm2(dr) < r2max) f(j, dr);
      }
    });
  }

 private:
  void bin(const std::vector<Vec<D>>& position) {
    int nc = 1;
    for (int m = 0; m < D; ++m) nc *= nc_[m];
    cell_.resize(position.size());
    start_.assign(nc + 1, 0);
    for (std::size_t i = 0; i < position.size(); ++i) {
      const Vec<D> s = box_.fractional(position[i]);
      int c = 0, scale = 1;
      for (int m = 0; m < D; ++m) {
        const int k = std::clamp(int(std::floor(s[m] * nc_[m])), 0, nc_[m] - 1);
        c += k * scale;
        scale *= nc_[m];
      }
      cell_[i] = c;
      ++start_[c + 1];
    }
    for (int c = 0; c < nc; ++c) start_[c + 1] += start_[c];
    order_.resize(position.size());
    std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < position.size(); ++i) order_[next[cell_[i]]++] = std::uint32_t(i);
  }

  void make_stencil() {
    // The longest diagonal of one cell bounds how far two points of cells
    // whose centres are dc apart can be closer than dc.
    double diagonal = 0;
    for (int signs = 0; signs < (1 << D); ++signs) {
      Vec<D> d;
      for (int m = 0; m < D; ++m) d += box_.lattice_vector(m) * (((signs >> m) & 1 ? 1.0 : -1.0) / nc_[m]);
      diagonal = std::max(diagonal, std::sqrt(norm2(d)));
    }
    Image<D> o;
    for (int m = 0; m < D; ++m) o[m] = -span_[m];
    while (true) {
      Vec<D> dc;
      for (int m = 0; m < D; ++m) dc += box_.lattice_vector(m) * (double(o[m]) / nc_[m]);
      // Two points of the cells are dc + sum_m t_m a_m / nc_m apart (|t_m| <= 1):
      // projected on dc, at least |dc| - sum_m |a_m . e_dc| / nc_m.
      const double centre = std::sqrt(norm2(dc));
      double along = 0;
      for (int m = 0; m < D; ++m) along += std::abs(dot(box_.lattice_vector(m), dc)) / (centre * nc_[m]);
      if (centre - diagonal < reach_ && (centre == 0 || centre - along < reach_)) {
        full_.push_back(o);
        bool positive = false;  // lexicographically after 0 (last axis most significant)
        for (int m = D - 1; m >= 0; --m)
          if (o[m] != 0) {
            positive = o[m] > 0;
            break;
          }
        if (positive) half_.push_back(o);
      }
      int m = 0;
      while (m < D && ++o[m] > span_[m]) {
        o[m] = -span_[m];
        ++m;
      }
      if (m == D) break;
    }
  }

  Box<D> box_;
  double reach_;
  Image<D> nc_{}, span_{};
  std::vector<int> cell_;
  std::vector<std::uint32_t> start_, order_;
  std::vector<Image<D>> full_, half_;
};

}  // namespace granflow::analysis
