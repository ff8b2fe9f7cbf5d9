// MD energy-drop events from a sampled U(t): maximal runs of strictly
// decreasing samples whose total drop U(first) - U(last) exceeds
//   threshold = max(absolute, relative * noise),
// where noise is the median of |U(i+1) - U(i)| over the whole series (the
// typical step-to-step change, which loading and fluctuations set and a few
// large drops do not move). A run shorter than the threshold is noise and is
// dropped whole. For uncorrelated noise on U a decreasing run of noise
// falls by up to the noise's range (~6.5 x the median |dU| over a few
// hundred samples), hence the default relative factor 8. Each event: strain/step/time at the run's first sample,
// size U(first) - U(last), stress drop sigma(first) - sigma(last),
// duration and strain span between the two samples.
#pragma once
#include <cstdint>
#include <vector>

#include "avalanche/event_catalogue.hpp"

namespace granflow::avalanche {

struct DropThreshold {
  double absolute = 0.0;  // [k_s (2R_S)^2]
  double relative = 8.0;  // in units of the median |dU| between samples
};

struct EnergySeries {
  std::vector<std::int64_t> step;
  std::vector<double> time, strain, potential_energy, shear_stress;
};

// The median |U(i+1) - U(i)|; 0 for fewer than two samples.
double step_noise(const std::vector<double>& energy);

// The threshold actually applied to this series.
double applied_threshold(const EnergySeries& series, const DropThreshold& threshold);

// Throws std::invalid_argument when the columns differ in length or a value
// is not finite.
EventCatalogue detect_drops(const EnergySeries& series, const DropThreshold& threshold);

// The median |U(i+1) - U(i)| over pairs of samples both at strain >
// steady_strain: the noise of the steady state, which the loading transient
// does not inflate. 0 for fewer than two such samples.
double steady_noise(const EnergySeries& series, double steady_strain);

// The drops of detect_drops with the cut `cut` [energy], after joining a
// decreasing run to the event before it when the rise between them is below
// `merge_rise` [energy] and the run ends lower (a drop interrupted by a noise
// uptick is one drop; its size is the net fall). merge_rise = 0 joins nothing.
// Throws as detect_drops.
EventCatalogue find_drops(const EnergySeries& series, double cut, double merge_rise = 0);

}  // namespace granflow::avalanche
