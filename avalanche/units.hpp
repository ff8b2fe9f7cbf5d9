// Run files are in code units (k_s = 1, lengths in 2 R_S = 1); fssa reports
// in the units of docs/physics.md section 1: lengths in d_m = 1.2 (2 R_S),
// energies in k_s d_m^2, stresses in k_s / d_m^(d-2).
#pragma once
#include <cmath>
#include <string>

namespace granflow::avalanche {

inline constexpr double kMeanDiameter = 1.2;  // d_m in code lengths

inline double length_in_dm(double code) { return code / kMeanDiameter; }
inline double energy_in_dm(double code) { return code / (kMeanDiameter * kMeanDiameter); }
inline double stress_in_dm(double code, int d) { return code * std::pow(kMeanDiameter, d - 2); }

inline std::string length_unit() { return "d_m"; }
inline std::string energy_unit() { return "k_s d_m^2"; }
inline std::string stress_unit(int d) { return d == 2 ? "k_s" : "k_s / d_m"; }

}  // namespace granflow::avalanche
