// L-BFGS through NLopt (NLOPT_LD_LBFGS), stopped by granflow's force test
// from inside the objective callback.
#pragma once
#include <vector>

#include "minimiser.hpp"

namespace granflow::minimisation {

class Lbfgs final : public Minimiser {
 public:
  std::string_view name() const override { return "lbfgs"; }
  MinimiserResult minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) override;

 private:
  std::vector<double> force_, stop_x_, best_x_, ref_x_, ref_f_;
};

}  // namespace granflow::minimisation
