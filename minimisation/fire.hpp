// FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)):
// damped inertial descent with semi-implicit Euler steps, written here.
// One force evaluation per step. A step moves no particle further than
// min(max_step, max_step_hint()); the half step back after an uphill step
// retracts at most half of the previous one. Work arrays are kept between
// calls, so one instance serves a whole AQS run without reallocating.
#pragma once
#include <vector>

#include "minimiser.hpp"

namespace granflow::minimisation {

class Fire final : public Minimiser {
 public:
  std::string_view name() const override { return "fire"; }
  MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) override;

 private:
  std::vector<double> force_, velocity_;
};

}  // namespace granflow::minimisation
