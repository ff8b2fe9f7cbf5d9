// Run files are in code units (k_s = 1, lengths in 2 R_S = 1); fssa reports
// in the units of docs/physics.md section 1: lengths in the run's mean
// diameter d_m = R_S + R_L (1.2 at the default size ratio 1.4, but taken from
// each file's radii), energies in k_s d_m^2, stresses in k_s / d_m^(d-2).
#pragma once
#include <cmath>
#include <string>

namespace granflow::avalanche {

struct Units {
  double d_m = 0;  // mean diameter in code lengths

  double length(double code) const { return code / d_m; }
  double energy(double code) const { return code / (d_m * d_m); }
  double stress(double code, int d) const { return code * std::pow(d_m, d - 2); }
};

inline std::string length_unit() { return "d_m"; }
inline std::string energy_unit() { return "k_s d_m^2"; }
inline std::string stress_unit(int d) { return d == 2 ? "k_s" : "k_s / d_m"; }

}  // namespace granflow::avalanche
