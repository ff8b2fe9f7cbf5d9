// One MD energy-drop threshold for every run of a joint (tau, d_f) collapse
// (docs/physics.md section 6). Each run's noise, the median |dU| of its steady
// window, grows like sqrt N (like L^1.5 in 3D): cutting each run at a
// multiple of its own noise moves the lower cut with L and normalises each
// size's density over a different range, which the collapse then reads as
// scaling. One common cut, a multiple of the largest run's noise, cuts all
// sizes alike.
//
// The default multiple is 4, from the scan on the synthetic series of
// tests/avalanche/test_fssa_threshold.cpp (white noise on U, median |dU|
// growing like L^1.5, truth tau 1.3, d_f 2.5): collapse quality 23, 16 at
// 1, 2 x (the largest sizes' noise runs, and the noise's smear of their
// smallest drops, are in the catalogue), 1.1 at 4 and 8 x, where d_f is 2.42
// and 2.39. On the LAMMPS series (issue 23) the joint fit gave d_f 1.70 at
// 1 x, 1.55 at 2 x and 2.1 at 8 x (few events): read the scan's quality
// column before trusting any one cut.
#pragma once
#include <optional>
#include <vector>

#include "avalanche/run_events.hpp"

namespace granflow::avalanche {

struct ThresholdOptions {
  std::optional<double> absolute;             // --threshold [k_s (2R_S)^2]: the common cut
  double multiple = 4.0;                      // else this x the largest steady noise
  std::vector<double> scan{0.5, 1, 2, 4, 8};  // multiples of the threshold scan
};

// The largest steady noise of the MD runs [k_s (2R_S)^2]; 0 without MD runs.
double largest_noise(const std::vector<RunEvents>& runs);

// `absolute` when given, else multiple x largest_noise [k_s (2R_S)^2].
double common_threshold(const std::vector<RunEvents>& runs, const ThresholdOptions& options);

// Each MD run's events become its drops above `cut` (threshold = cut); AQS
// runs keep their events (the minimiser separates them, no noise to cut).
void apply_common_threshold(std::vector<RunEvents>& runs, double cut);

// A run's drops above its own relative cut (the reference study's per-run
// noise threshold); an AQS run's events.
EventCatalogue own_threshold_events(const RunEvents& run);

}  // namespace granflow::avalanche
