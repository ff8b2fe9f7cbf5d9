#include "minimiser.hpp"

#include <stdexcept>
#include <string>

#include "fire.hpp"
#include "gradient_flow.hpp"
#include "lbfgs.hpp"

namespace granflow::minimisation {

std::unique_ptr<Minimiser> make_minimiser(MinimiserKind kind) {
  switch (kind) {
    case MinimiserKind::fire:
      return std::make_unique<Fire>();
    case MinimiserKind::lbfgs:
      return std::make_unique<Lbfgs>();
    case MinimiserKind::gradient_flow:
      return std::make_unique<GradientFlow>();
  }
  throw std::logic_error("unknown MinimiserKind");
}

std::unique_ptr<Minimiser> make_minimiser(std::string_view name) {
  for (std::size_t k = 0; k < kMinimiserNames.size(); ++k)
    if (name == kMinimiserNames[k]) return make_minimiser(MinimiserKind(k));
  std::string choices;
  for (auto c : kMinimiserNames) choices += (choices.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  throw std::invalid_argument("unknown minimiser \"" + std::string(name) + "\" (choices: " + choices + ")");
}

namespace detail {

void check_arguments(const Objective& objective, std::span<const double> x, const MinimiserSettings& settings) {
  if (objective.dimension() < 1) throw std::invalid_argument("objective dimension must be at least 1");
  if (x.size() != objective.size())
    throw std::invalid_argument("minimise: x has " + std::to_string(x.size()) + " entries, the objective expects " +
                                std::to_string(objective.size()));
  settings.validate();
  // Checked here, not in the C callbacks: an exception must not cross NLopt or CVODE.
  if (settings.convergence.kind == ToleranceKind::relative && !objective.force_scale())
    throw std::invalid_argument("relative force tolerance: the objective provides no force scale");
}

}  // namespace detail

}  // namespace granflow::minimisation
