// The team size of a minimiser whose evaluations each open their own
// parallel regions (L-BFGS and gradient flow: NLopt and CVODE call back on
// one thread, so no team can span a whole minimisation as FIRE's does).
// Each minimisation runs under ThreadCap at the size TeamSizeChoice
// prefers and is timed for the next; the result does not depend on it.
#pragma once
#include <chrono>

#include "convergence.hpp"
#include "team.hpp"

namespace granflow::minimisation {

class ChosenTeam {
 public:
  template <class Minimisation>
  MinimiserResult run(Minimisation&& minimisation) {
    const int full = full_team_size();
    const int size = choice_.next(full);
    const auto start = std::chrono::steady_clock::now();
    MinimiserResult r;
    {
      const ThreadCap cap(size);
      r = minimisation();
    }
    if (r.force_evaluations >= TeamSizeChoice::kFewestTimed)
      choice_.record(size, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                     double(r.force_evaluations));
    return r;
  }

  int preferred(int full) const { return choice_.preferred(full); }

 private:
  TeamSizeChoice choice_;
};

}  // namespace granflow::minimisation
