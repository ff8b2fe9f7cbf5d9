// FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)):
// damped inertial descent with semi-implicit Euler steps, written here.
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
