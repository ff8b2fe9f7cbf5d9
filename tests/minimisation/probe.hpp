// Test wrapper around an objective: remembers the last point evaluated (to
// check the "last evaluation is at the returned x" contract) and can turn
// the energy or a force entry into NaN from a given evaluation on.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "objective.hpp"

namespace granflow::minimisation::landscape {

class Probe final : public Objective {
 public:
  enum class Fault { none, energy, force };

  explicit Probe(Objective& inner, Fault fault = Fault::none, std::int64_t fault_from = 0)
      : inner_(inner), fault_(fault), fault_from_(fault_from) {}

  std::size_t particles() const override { return inner_.particles(); }
  int dimension() const override { return inner_.dimension(); }
  double max_step_hint() const override { return inner_.max_step_hint(); }
  std::optional<double> force_scale() const override { return inner_.force_scale(); }

  double evaluate(std::span<const double> x, std::span<double> force) override {
    ++calls;
    last_x.assign(x.begin(), x.end());
    double u = inner_.evaluate(x, force);
    if (fault_ != Fault::none && calls >= fault_from_) {
      if (fault_ == Fault::energy)
        u = std::numeric_limits<double>::quiet_NaN();
      else
        force[force.size() / 2] = std::numeric_limits<double>::quiet_NaN();
    }
    last_energy = u;
    return u;
  }

  std::int64_t calls = 0;
  std::vector<double> last_x;
  double last_energy = 0;

 private:
  Objective& inner_;
  Fault fault_;
  std::int64_t fault_from_;
};

}  // namespace granflow::minimisation::landscape
