// The three minimisers by kind and by name: the choices of aqs.minimiser
// (the config parses the name into the kind once) and of make_minimiser.
// Dependency-free, so the config layer can take the names from here.
#pragma once
#include <array>
#include <string_view>

namespace granflow::minimisation {

enum class MinimiserKind { fire, lbfgs, gradient_flow };

// Indexed by MinimiserKind; each is also that minimiser's name().
inline constexpr std::array<std::string_view, 3> kMinimiserNames{"fire", "lbfgs", "gradient-flow"};

}  // namespace granflow::minimisation
