// The event sizes of a route's runs, grouped by system size L for the fits
// and their bootstrap: Delta E in k_s d_m^2, L in d_m, each event's strain
// block (bootstrap.hpp) from its run's steady window.
#pragma once
#include <functional>
#include <vector>

#include "avalanche/bootstrap.hpp"
#include "avalanche/run_events.hpp"

namespace granflow::avalanche {

// Runs of one N and phi share L to rounding: the same within a relative 1e-6.
bool same_length(double a, double b);

// Which catalogue of a run to take (its events, its drops above some cut).
using CatalogueOf = std::function<EventCatalogue(const RunEvents&)>;

// One SizeRuns per distinct L of `runs` (sorted by L), in order, sizes
// without events included; `blocks` strain blocks per run.
std::vector<SizeRuns> size_samples(const std::vector<RunEvents>& runs, const CatalogueOf& catalogue,
                                   std::size_t blocks);

// The sizes with at least one event.
std::vector<SizeRuns> with_events(const std::vector<SizeRuns>& sizes);

}  // namespace granflow::avalanche
