// Gradient flow dx/dt = F(x), the overdamped steepest-descent path,
// integrated by SUNDIALS CVODE until granflow's force test holds.
#pragma once
#include <vector>

#include "chosen_team.hpp"
#include "minimiser.hpp"

namespace granflow::minimisation {

class GradientFlow final : public Minimiser {
 public:
  std::string_view name() const override { return "gradient-flow"; }
  // On the team size that took less time per evaluation so far (ChosenTeam).
  MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) override {
    return team_.run([&] { return minimise_on_this_team(objective, x, settings); });
  }
  int team_size(int full) const override { return team_.preferred(full); }

 private:
  MinimiserResult minimise_on_this_team(Objective& objective, std::span<double> x, const MinimiserSettings& settings);
  ChosenTeam team_;
  std::vector<double> stop_x_;
};

}  // namespace granflow::minimisation
