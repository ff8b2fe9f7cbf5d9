#include "analysis/fits.hpp"

#include <nlopt.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granflow::analysis {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (n < 2 || y.size() != x.size()) throw std::invalid_argument("fit_line: needs >= 2 points");
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(i, 0) = 1;
    A(i, 1) = x[i];
    b(i) = y[i];
  }
  const Eigen::Vector2d p = A.colPivHouseholderQr().solve(b);
  LineFit f;
  f.intercept = p(0);
  f.slope = p(1);
  f.points = int(n);
  if (n > 2) {
    const double s2 = (A * p - b).squaredNorm() / double(n - 2);
    const Eigen::Matrix2d cov = s2 * (A.transpose() * A).inverse();
    f.slope_stderr = std::sqrt(cov(1, 1));
  } else {
    f.slope_stderr = std::numeric_limits<double>::quiet_NaN();
  }
  return f;
}

namespace {

// Sufficient statistics of the sample and the support of the model.
struct Likelihood {
  double n = 0, sum_log = 0, sum_size = 0;
  std::int64_t n_min = 1, n_max = 1;

  // Moments of the model at (alpha, nu): Z, <log N>, <N>, and the second
  // moments for the information matrix. Summed from the largest term down
  // relative to the largest log weight, so no overflow.
  struct Moments {
    double log_z, mean_log, mean_n, var_log, var_n, cov;
  };
  Moments moments(double alpha, double nu) const {
    double top = -std::numeric_limits<double>::infinity();
    for (std::int64_t k = n_min; k <= n_max; ++k) top = std::max(top, -alpha * std::log(double(k)) - k / nu);
    double z = 0, s_l = 0, s_n = 0, s_ll = 0, s_nn = 0, s_ln = 0;
    for (std::int64_t k = n_min; k <= n_max; ++k) {
      const double l = std::log(double(k)), w = std::exp(-alpha * l - k / nu - top);
      z += w;
      s_l += w * l;
      s_n += w * k;
      s_ll += w * l * l;
      s_nn += w * double(k) * k;
      s_ln += w * l * k;
    }
    Moments m{};
    m.log_z = top + std::log(z);
    m.mean_log = s_l / z;
    m.mean_n = s_n / z;
    m.var_log = s_ll / z - m.mean_log * m.mean_log;
    m.var_n = s_nn / z - m.mean_n * m.mean_n;
    m.cov = s_ln / z - m.mean_log * m.mean_n;
    return m;
  }
  // Negative log-likelihood.
  double nll(double alpha, double nu) const { return alpha * sum_log + sum_size / nu + n * moments(alpha, nu).log_z; }
};

// NLopt objective in (alpha, log nu) with its gradient.
double objective(unsigned, const double* x, double* grad, void* data) {
  const auto* L = static_cast<const Likelihood*>(data);
  const double alpha = x[0], nu = std::exp(x[1]);
  const auto m = L->moments(alpha, nu);
  if (grad) {
    grad[0] = L->sum_log - L->n * m.mean_log;
    // d/d(log nu) = nu d/dnu; d(log Z)/dnu = <N>/nu^2
    grad[1] = nu * (-L->sum_size / (nu * nu) + L->n * m.mean_n / (nu * nu));
  }
  return alpha * L->sum_log + L->sum_size / nu + L->n * m.log_z;
}

}  // namespace

CutoffPowerLawFit fit_cutoff_power_law(const std::vector<std::int64_t>& count, std::int64_t n_min, std::int64_t n_max) {
  if (n_min < 1 || n_max < n_min || std::int64_t(count.size()) <= n_max)
    throw std::invalid_argument("fit_cutoff_power_law: bad support");
  Likelihood L;
  L.n_min = n_min;
  L.n_max = n_max;
  int distinct = 0;
  for (std::int64_t k = n_min; k <= n_max; ++k) {
    if (count[k] == 0) continue;
    ++distinct;
    L.n += double(count[k]);
    L.sum_log += double(count[k]) * std::log(double(k));
    L.sum_size += double(count[k]) * double(k);
  }
  CutoffPowerLawFit fit;
  fit.samples = std::int64_t(L.n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  fit.alpha = fit.nu = fit.alpha_stderr = fit.nu_stderr = fit.log_likelihood = nan;
  if (distinct < 2) return fit;  // one size only: no shape to fit

  nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, 2);
  const double lower[2] = {-10.0, std::log(1e-2)}, upper[2] = {10.0, std::log(1e3 * double(n_max))};
  nlopt_set_lower_bounds(opt, lower);
  nlopt_set_upper_bounds(opt, upper);
  nlopt_set_min_objective(opt, objective, &L);
  nlopt_set_ftol_rel(opt, 1e-14);
  nlopt_set_xtol_rel(opt, 1e-10);
  nlopt_set_maxeval(opt, 2000);
  double x[2] = {1.0, std::log(std::max(2.0, L.sum_size / L.n))};
  double value = 0;
  const nlopt_result status = nlopt_optimize(opt, x, &value);
  nlopt_destroy(opt);
  fit.converged = status > 0;
  fit.alpha = x[0];
  fit.nu = std::exp(x[1]);
  fit.log_likelihood = -value;

  // Observed information in (alpha, nu): the Hessian of the negative log-likelihood.
  const double nu = fit.nu;
  const auto m = L.moments(fit.alpha, nu);
  Eigen::Matrix2d H;
  H(0, 0) = L.n * m.var_log;
  H(0, 1) = H(1, 0) = -L.n * m.cov / (nu * nu);
  H(1, 1) = 2 * L.sum_size / (nu * nu * nu) + L.n * (m.var_n / std::pow(nu, 4) - 2 * m.mean_n / std::pow(nu, 3));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(H);
  if (eig.eigenvalues().minCoeff() > 0) {
    const Eigen::Matrix2d cov = H.inverse();
    fit.alpha_stderr = std::sqrt(cov(0, 0));
    fit.nu_stderr = std::sqrt(cov(1, 1));
  }
  return fit;
}

}  // namespace granflow::analysis
