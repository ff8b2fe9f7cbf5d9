// Observables of a state (docs/physics.md section 4) from the contact sums of a
// force evaluation and the nonaffine velocities.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "forces.hpp"
#include "state_observables.hpp"
#include "particles.hpp"

namespace granflow {

// The kinetic sums of the observables: sum |v|^2 and sum m v_a v_b, made in
// fixed blocks of particles added in block order, so that the value is the
// same whichever threads made the blocks (md makes them in its step's team).
inline constexpr std::size_t kKineticBlock = 512;

template <int D>
struct KineticSums {
  double v2 = 0;
  std::array<double, D * D> mvv{};

  void add(const KineticSums& o) {
    v2 += o.v2;
    for (int k = 0; k < D * D; ++k) mvv[k] += o.mvv[k];
  }
};

inline std::size_t kinetic_blocks(std::size_t n) { return (n + kKineticBlock - 1) / kKineticBlock; }

template <int D>
KineticSums<D> kinetic_block(const Particles<D>& p, std::size_t block) {
  KineticSums<D> s;
  const std::size_t end = std::min(p.size(), (block + 1) * kKineticBlock);
  for (std::size_t i = block * kKineticBlock; i < end; ++i) {
    const Vec<D>& v = p.velocity[i];
    s.v2 += norm2(v);
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) s.mvv[a * D + b] += p.mass * v[a] * v[b];
  }
  return s;
}

template <int D>
KineticSums<D> kinetic_sums(const Particles<D>& p) {
  KineticSums<D> total;
  for (std::size_t b = 0; b < kinetic_blocks(p.size()); ++b) total.add(kinetic_block(p, b));
  return total;
}

template <int D>
double kinetic_energy(const Particles<D>& p) {
  double k = 0;
  for (const auto& v : p.velocity) k += norm2(v);
  return 0.5 * p.mass * k;
}

// Iteratively removes rattlers (particles with fewer than d+1 contacts among
// the remaining ones) and returns the coordination of what stays, 2 N_c / N'.
template <int D>
double coordination_without_rattlers(std::size_t n, const PairList<D>& list,
                                     const std::vector<std::uint8_t>& in_contact) {
  const auto& start = list.start();
  const auto& entry = list.entries();
  std::vector<bool> alive(n, true);
  std::vector<std::uint16_t> z(n);  // contacts of a particle: a few dozen at most
  for (bool changed = true; changed;) {
    changed = false;
    std::fill(z.begin(), z.end(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
        const std::uint32_t j = PairEntry::index(entry[q]);
        if (in_contact[q] && alive[j]) {
          ++z[i];
          ++z[j];
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i)
      if (alive[i] && z[i] < D + 1) {
        alive[i] = false;
        changed = true;
      }
  }
  std::int64_t kept = 0, contacts = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) {
      ++kept;
      contacts += z[i];
    }
  return kept > 0 ? double(contacts) / double(kept) : 0.0;
}

// From the contact sums of an evaluation of this state; the coordination
// without rattlers costs a pass of its own and is left NaN unless asked for.
template <int D>
StateObservables make_observables(const Particles<D>& p, const Box<D>& box, const PairList<D>& list,
                                  const ContactSums<D>& sums, bool with_rattlers = true,
                                  const KineticSums<D>* kinetic = nullptr) {
  StateObservables o;
  const double inv_v = 1.0 / box.volume();
  o.potential_energy = sums.energy;
  o.pressure_tensor.assign(D * D, 0.0);
  o.pressure_tensor_kinetic.assign(D * D, 0.0);
  o.pressure_tensor_elastic.assign(D * D, 0.0);
  o.pressure_tensor_damping.assign(D * D, 0.0);
  // K and the kinetic tensor: given (made in parallel by the caller) or made here.
  const KineticSums<D> ks = kinetic ? *kinetic : kinetic_sums(p);
  o.kinetic_energy = 0.5 * p.mass * ks.v2;
  for (int k = 0; k < D * D; ++k) {
    o.pressure_tensor_kinetic[k] = ks.mvv[k] * inv_v;
    o.pressure_tensor_elastic[k] = sums.virial_elastic[k] * inv_v;
    o.pressure_tensor_damping[k] = sums.virial_damping[k] * inv_v;
    o.pressure_tensor[k] = o.pressure_tensor_kinetic[k] + o.pressure_tensor_elastic[k] + o.pressure_tensor_damping[k];
  }
  double trace = 0;
  for (int a = 0; a < D; ++a) trace += o.pressure_tensor[a * D + a];
  o.pressure = trace / D;
  o.shear_stress = -0.5 * (o.pressure_tensor[0 * D + 1] + o.pressure_tensor[1 * D + 0]);
  o.coordination = 2.0 * double(sums.contacts) / double(p.size());
  if (with_rattlers) {
    std::vector<std::uint8_t> in_contact;
    contact_flags(p, box, list, in_contact);
    o.coordination_no_rattlers = coordination_without_rattlers<D>(p.size(), list, in_contact);
  }
  return o;
}

}  // namespace granflow
