// One interface for the three minimisers and the factory that picks one by
// its kind or its name (minimiser_kind.hpp).
#pragma once
#include <array>
#include <memory>
#include <span>
#include <string_view>

#include "convergence.hpp"
#include "minimiser_kind.hpp"
#include "objective.hpp"
#include "settings.hpp"

namespace granflow::minimisation {

class Minimiser {
 public:
  virtual ~Minimiser() = default;
  virtual std::string_view name() const = 0;

  // Minimises objective's U starting from x (N d entries) and leaves the
  // result in x. Throws std::invalid_argument on a size mismatch or bad
  // settings; every other outcome is the result's status. Not thread-safe:
  // one minimise() per instance at a time (instances keep work arrays).
  virtual MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) = 0;

  // The threads this minimiser's next in-place run would likely take, of
  // `full` allowed: the work around its runs (a strain step, the sums of
  // the minimum) may follow it (ThreadCap, team.hpp).
  virtual int team_size(int full) const { return full; }
};

std::unique_ptr<Minimiser> make_minimiser(MinimiserKind kind);

// One of kMinimiserNames; any other name throws std::invalid_argument
// naming the value and the choices.
std::unique_ptr<Minimiser> make_minimiser(std::string_view name);

namespace detail {
// The checks every minimise() does first.
void check_arguments(const Objective& objective, std::span<const double> x, const MinimiserSettings& settings);
}  // namespace detail

}  // namespace granflow::minimisation
