// FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)):
// damped inertial descent with semi-implicit Euler steps, written here.
// One force evaluation per step. A step moves no particle further than
// min(max_step, max_step_hint()); the half step back after an uphill step
// retracts at most half of the previous one. Work arrays are kept between
// calls, so one instance serves a whole AQS run without reallocating.
#pragma once
#include <vector>

#include "minimiser.hpp"
#include "team.hpp"

namespace granflow::minimisation {

class Fire final : public Minimiser {
 public:
  std::string_view name() const override { return "fire"; }
  MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) override;

  // In place (an objective that lends its arrays), each minimisation runs
  // on one team of threads: by default (chosen) of the size that took less
  // time per evaluation in this instance's earlier runs (TeamSizeChoice,
  // team.hpp), a team on trial going on alone if it is slower than one
  // thread at its probe step; full always takes every thread allowed
  // (benchmarks of the team itself); full_then_alone takes them and goes on
  // alone at the probe (tests of that path). The result is the same.
  enum class TeamPolicy { chosen, full, full_then_alone };
  void team_policy(TeamPolicy policy) { policy_ = policy; }
  int team_size(int full) const override { return policy_ == TeamPolicy::chosen ? team_size_.preferred(full) : full; }

 private:
  std::vector<double> force_, velocity_;
  TeamSizeChoice team_size_;
  TeamPolicy policy_ = TeamPolicy::chosen;
};

}  // namespace granflow::minimisation
