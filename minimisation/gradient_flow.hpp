// Gradient flow dx/dt = F(x), the overdamped steepest-descent path,
// integrated by SUNDIALS CVODE until granflow's force test holds.
#pragma once
#include <vector>

#include "minimiser.hpp"

namespace granflow::minimisation {

class GradientFlow final : public Minimiser {
 public:
  std::string_view name() const override { return "gradient-flow"; }
  MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) override;

 private:
  std::vector<double> stop_x_;
};

}  // namespace granflow::minimisation
