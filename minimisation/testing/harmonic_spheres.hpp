// Test landscape: harmonic soft spheres (d = 3) or disks (d = 2), all pairs,
// U = sum over overlapping pairs k (R_i + R_j - r_ij)^2 / 2, in open space
// (box = 0) or a periodic cube/square of side box (no shear). The brute-force
// reference the minimisers are tested on; it also gives the analytic Hessian
// and the contact network so tests can derive their bounds.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "objective.hpp"

namespace granflow::minimisation::landscape {

class HarmonicSpheres final : public Objective {
 public:
  HarmonicSpheres(int d, std::vector<double> radius, double box = 0, double stiffness = 1)
      : d_(d), radius_(std::move(radius)), box_(box), k_(stiffness) {}

  std::size_t particles() const override { return radius_.size(); }
  int dimension() const override { return d_; }
  double max_step_hint() const override { return max_step_; }
  std::optional<double> force_scale() const override { return scale_; }

  void set_max_step_hint(double h) { max_step_ = h; }
  double box() const { return box_; }
  const std::vector<double>& radius() const { return radius_; }

  double evaluate(std::span<const double> x, std::span<double> force) override {
    std::fill(force.begin(), force.end(), 0.0);
    double u = 0, sum_f = 0;
    std::int64_t contacts = 0;
    for_each_contact(x, [&](std::size_t i, std::size_t j, const double* dr, double r, double zeta) {
      u += 0.5 * k_ * zeta * zeta;
      sum_f += k_ * zeta;
      ++contacts;
      for (int a = 0; a < d_; ++a) {
        const double f = k_ * zeta * dr[a] / r;
        force[d_ * i + a] += f;
        force[d_ * j + a] -= f;
      }
    });
    scale_ = contacts > 0 ? sum_f / double(contacts) : 0.0;
    return u;
  }

  // Contacts of each particle at x.
  std::vector<int> contact_numbers(std::span<const double> x) const {
    std::vector<int> z(particles(), 0);
    for_each_contact(x, [&](std::size_t i, std::size_t j, const double*, double, double) { ++z[i]; ++z[j]; });
    return z;
  }

  // Dense Hessian of U at x, row-major (N d) x (N d). A pair block is
  // k [n n^T - (zeta / r)(I - n n^T)].
  std::vector<double> hessian(std::span<const double> x) const {
    const std::size_t m = size();
    std::vector<double> h(m * m, 0.0);
    for_each_contact(x, [&](std::size_t i, std::size_t j, const double* dr, double r, double zeta) {
      for (int a = 0; a < d_; ++a)
        for (int b = 0; b < d_; ++b) {
          const double nn = dr[a] * dr[b] / (r * r);
          const double kab = k_ * (nn - (zeta / r) * ((a == b ? 1.0 : 0.0) - nn));
          const std::size_t ia = d_ * i + a, ib = d_ * i + b, ja = d_ * j + a, jb = d_ * j + b;
          h[ia * m + ib] += kab;
          h[ja * m + jb] += kab;
          h[ia * m + jb] -= kab;
          h[ja * m + ib] -= kab;
        }
    });
    return h;
  }

 private:
  // Calls fn(i, j, dr, r, zeta) for every overlapping pair i < j in index
  // order, dr = x_i - x_j by the minimum image.
  template <class Fn>
  void for_each_contact(std::span<const double> x, Fn&& fn) const {
    const std::size_t n = particles();
    double dr[3];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        double r2 = 0;
        for (int a = 0; a < d_; ++a) {
          double s = x[d_ * i + a] - x[d_ * j + a];
          if (box_ > 0) s -= box_ * std::round(s / box_);
          dr[a] = s;
          r2 += s * s;
        }
        const double sigma = radius_[i] + radius_[j];
        if (!(r2 < sigma * sigma)) continue;
        const double r = std::sqrt(r2);
        fn(i, j, dr, r, sigma - r);
      }
  }

  int d_;
  std::vector<double> radius_;
  double box_, k_;
  double max_step_ = std::numeric_limits<double>::infinity();
  double scale_ = 0;
};

}  // namespace granflow::minimisation::landscape
