// The engine as a minimiser's Objective: U = sum k zeta^2 / 2 and its force
// at fixed strain, from the pair list and the harmonic law (forces.hpp).
//
// The minimiser's x holds the continuous positions in tag order. The engine
// keeps its own order, re-sorted at pair-list rebuilds, with positions
// wrapped into the box; image[t] remembers the lattice shift between x and
// the engine's copy of tag t (fixed between rebuilds, since the strain is
// fixed during a minimisation), so evaluate() accepts any x. The rebuild
// test is the list's own displacement test.
#pragma once
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "forces.hpp"
#include "neighbours.hpp"
#include "objective.hpp"
#include "particles.hpp"

namespace granflow {

template <int D>
class EngineObjective final : public minimisation::Objective {
 public:
  EngineObjective(Particles<D>& p, Box<D>& box, PairList<D>& list, Harmonic law, double strain)
      : p_(p), box_(box), list_(list), law_(law), strain_(strain), index_(p.index_of_tag()), image_(p.size()) {}

  std::size_t particles() const override { return p_.size(); }
  int dimension() const override { return D; }

  // The engine's positions as the minimiser's x (tag order).
  std::vector<double> positions() const {
    std::vector<double> x(p_.size() * D);
    for (std::size_t t = 0; t < p_.size(); ++t)
      for (int a = 0; a < D; ++a) x[t * D + a] = p_.position[index_[t]][a] + image_[t][a];
    return x;
  }

  double evaluate(std::span<const double> x, std::span<double> force) override {
    for (std::size_t t = 0; t < p_.size(); ++t)
      for (int a = 0; a < D; ++a) p_.position[index_[t]][a] = x[t * D + a] - image_[t][a];
    if (needs_rebuild()) rebuild(x);
    sums_ = energy_and_forces(p_, box_, list_, HarmonicEnergyOnly{law_});
    for (std::size_t t = 0; t < p_.size(); ++t)
      for (int a = 0; a < D; ++a) force[t * D + a] = p_.force[index_[t]][a];
    return sums_.energy;
  }

  // An inertial step of FIRE moves no particle by more than a quarter of
  // the skin, so no contact is crossed between two rebuild tests.
  double max_step_hint() const override { return 0.25 * list_.skin(); }

  // The mean contact force k <zeta> of the last evaluation.
  std::optional<double> force_scale() const override {
    return sums_.contacts > 0 ? sums_.elastic_force / double(sums_.contacts) : 0.0;
  }

  // Energy, contacts and contact-force sum of the last evaluation (no virials).
  const ContactSums<D>& sums() const { return sums_; }

 private:
  bool needs_rebuild() const {
    bool non_finite = false;
    for (const auto& r : p_.position)
      for (int a = 0; a < D; ++a) non_finite = non_finite || !std::isfinite(r[a]);
    // A NaN goes to the minimiser as a NaN energy, not into the cell list.
    return !non_finite && list_.needs_rebuild(p_, strain_);
  }

  void rebuild(std::span<const double> x) {
    list_.rebuild(p_, box_, strain_);  // wraps and re-sorts
    index_ = p_.index_of_tag();
    for (std::size_t t = 0; t < p_.size(); ++t)
      for (int a = 0; a < D; ++a) image_[t][a] = x[t * D + a] - p_.position[index_[t]][a];
  }

  Particles<D>& p_;
  Box<D>& box_;
  PairList<D>& list_;
  Harmonic law_;
  double strain_;
  std::vector<std::uint32_t> index_;  // tag -> engine index
  std::vector<Vec<D>> image_;         // x_t - engine position of t
  ContactSums<D> sums_;
};

}  // namespace granflow
