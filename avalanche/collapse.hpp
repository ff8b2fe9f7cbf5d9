// Finite-size-scaling collapse of avalanche-size densities,
//   P_L(S) = L^(-d_f tau) F(S / L^d_f)   (i.e. P ~ S^-tau f(S/L^d_f)),
// judged in log-log coordinates X = ln S - d_f ln L, Y = ln P + d_f tau ln L
// by a quality in the Houdayer-Hartmann style: for each point, the points of
// the other sizes nearby (Gaussian kernel of the bin spacing) give a local
// straight line weighted by their errors; the quality is the mean of
// (Y - Y_line)^2 / (dY^2 + dY_line^2) over points that lie inside the other
// sizes' range (about 1 for a collapse within the errors). The kernel, not
// HH's bracketing pair, keeps the quality smooth: with the pair, d_f values
// that align the log bins of geometric size series are spuriously good. tau is
// identified by the amplitude of the normalised densities, so the form holds
// for tau > 1 with the smallest sizes well below L^d_f.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "avalanche/distributions.hpp"

namespace granflow::avalanche {

struct SizeCurve {
  double box_length = 0;  // L
  Density density;        // sizes ascending
};

struct CollapseBounds {
  double tau_min = 0.5, tau_max = 3.5;
  double d_f_min = 0.05, d_f_max = 4.0;
};

// Infinity when fewer than min_points points have neighbours (no overlap).
double collapse_quality(const std::vector<SizeCurve>& curves, double tau, double d_f,
                        std::size_t* points_used = nullptr);

struct CollapseFit {
  double tau = 0, d_f = 0, quality = 0;
  std::size_t points_used = 0, evaluations = 0;
};

// Minimises the quality: the best of the start points (a grid over the
// bounds and/or given points), then NLopt's Nelder-Mead from it. Empty when
// fewer than two sizes or no start gives an overlap.
struct Start {
  double tau, d_f;
};
struct FitStarts {
  int grid = 13;              // grid x grid points over the bounds; 0: none
  std::vector<Start> points;  // tried besides the grid
};
std::optional<CollapseFit> fit_collapse(const std::vector<SizeCurve>& curves, const CollapseBounds& bounds,
                                        const FitStarts& starts);
// The full 13 x 13 grid, or given `start`, that point alone.
std::optional<CollapseFit> fit_collapse(const std::vector<SizeCurve>& curves, const CollapseBounds& bounds,
                                        std::optional<Start> start = std::nullopt);

}  // namespace granflow::avalanche
