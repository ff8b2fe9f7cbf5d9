// Test landscape: U = sum_k lambda_k (x_k - c_k)^2 / 2, minimum at c, Hessian
// eigenvalues lambda_k (condition number max/min lambda). Header-only so
// tests and benchmarks can use it without a library.
#pragma once
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "objective.hpp"

namespace granflow::minimisation::landscape {

class QuadraticBowl final : public Objective {
 public:
  QuadraticBowl(int d, std::vector<double> stiffness, std::vector<double> centre)
      : d_(d), stiffness_(std::move(stiffness)), centre_(std::move(centre)) {}

  // n entries in particles of d, stiffness spaced geometrically from 1 to
  // condition_number, centre c_k = sin(k) (any fixed values would do).
  static QuadraticBowl with_condition_number(std::size_t n, int d, double condition_number) {
    std::vector<double> k(n), c(n);
    for (std::size_t i = 0; i < n; ++i) {
      k[i] = n > 1 ? std::pow(condition_number, double(i) / double(n - 1)) : 1.0;
      c[i] = std::sin(double(i));
    }
    return QuadraticBowl(d, std::move(k), std::move(c));
  }

  std::size_t particles() const override { return centre_.size() / std::size_t(d_); }
  int dimension() const override { return d_; }

  double evaluate(std::span<const double> x, std::span<double> force) override {
    double u = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double dx = x[i] - centre_[i];
      force[i] = -stiffness_[i] * dx;
      u += 0.5 * stiffness_[i] * dx * dx;
    }
    return u;
  }

  const std::vector<double>& centre() const { return centre_; }
  const std::vector<double>& stiffness() const { return stiffness_; }

 private:
  int d_;
  std::vector<double> stiffness_, centre_;
};

}  // namespace granflow::minimisation::landscape
