// L-BFGS through NLopt (NLOPT_LD_LBFGS), stopped by granflow's force test
// from inside the objective callback.
#pragma once
#include <vector>

#include "chosen_team.hpp"
#include "minimiser.hpp"

namespace granflow::minimisation {

class Lbfgs final : public Minimiser {
 public:
  std::string_view name() const override { return "lbfgs"; }
  // On the team size that took less time per evaluation so far (ChosenTeam).
  MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) override {
    return team_.run([&] { return minimise_on_this_team(objective, x, settings); });
  }
  int team_size(int full) const override { return team_.preferred(full); }

 private:
  MinimiserResult minimise_on_this_team(Objective& objective, std::span<double> x, const MinimiserSettings& settings);
  ChosenTeam team_;
  std::vector<double> force_, stop_x_, best_x_, ref_x_, ref_f_;
};

}  // namespace granflow::minimisation
