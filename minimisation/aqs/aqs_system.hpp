// The AQS state and its two moves (docs/physics.md section 3): the affine strain
// step (positions and offset) and the minimisation of U at fixed strain.
// Velocities are zero throughout; the pair list keeps its displacement
// rebuild test for the nonaffine moves of the minimiser.
#pragma once
#include <omp.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "minimisation/minimise_energy.hpp"
#include "neighbours.hpp"
#include "observables.hpp"
#include "particles.hpp"
#include "shear.hpp"

namespace granflow::aqs {

template <int D>
class AqsSystem {
 public:
  // Everything a step can be undone to (the refinement bisects a step).
  struct Saved {
    Particles<D> particles;
    Box<D> box;
    double strain;
    std::vector<Vec<D>> build_position;
    double build_offset, build_strain;
    ContactSums<D> sums;
  };

  // `law` holds k; `kind` picks its form (contact.law: Harmonic or Hertz).
  AqsSystem(Particles<D> particles, Box<D> box, double skin, Harmonic law, double strain = 0,
            ContactLawKind kind = ContactLawKind::linear)
      : p_(std::move(particles)),
        box_(box),
        law_(law),
        kind_(kind),
        list_(skin, 2.0 * max_radius(p_)),
        strain_(strain) {
    for (auto& v : p_.velocity) v = Vec<D>{};
  }

  // Builds the pair list and evaluates the state.
  void start() {
    list_.rebuild(p_, box_, strain_);
    sums_ = evaluate();
  }

  // Continues a checkpoint: the list as it was built, the forces re-evaluated
  // (the same bits: the evaluation is deterministic).
  void restore(double strain, const std::vector<Vec<D>>& build_position, double build_offset, double build_strain) {
    strain_ = strain;
    list_.restore(p_, build_position, build_offset, build_strain, box_);
    sums_ = evaluate();
  }

  void apply_strain(double dgamma) {
    const ThreadCap cap(threads_);
    apply_affine_strain(p_, box_, dgamma);
    strain_ += dgamma;
  }

  // U of the current positions (after an affine step, before minimising);
  // the pair list is rebuilt first when the step outgrew its skin, as the
  // minimiser's first evaluation would (so the minimisation that follows
  // starts from the same list and gives the same bits).
  double energy() {
    const ThreadCap cap(threads_);
    if (list_.needs_rebuild(p_, strain_)) list_.rebuild(p_, box_, strain_);
    sums_ = evaluate();
    return sums_.energy;
  }

  // Minimises U at the current strain; on return the forces and sums are
  // those of the returned state (the minimisers' contract).
  // The work of a step around its minimisation then takes the minimiser's
  // team size (ThreadCap): on a loaded machine each of its few OpenMP
  // regions on two threads cost milliseconds.
  minimisation::MinimiserResult minimise(minimisation::Minimiser& m, const minimisation::MinimiserSettings& s) {
    const auto r = with_law(kind_, law_, [&](const auto& law) {
      return minimisation::minimise_energy(p_, box_, list_, law, strain_, m, s, &sums_);
    });
    threads_ = m.team_size(omp_get_max_threads());
    return r;
  }

  Saved save() const {
    return {p_, box_, strain_, list_.build_position(), list_.build_offset(), list_.build_strain(), sums_};
  }

  void revert(const Saved& s) {
    const ThreadCap cap(threads_);
    p_ = s.particles;
    box_ = s.box;
    strain_ = s.strain;
    sums_ = s.sums;
    list_.restore(p_, s.build_position, s.build_offset, s.build_strain, box_);
  }

  // Positions in tag order as continuous coordinates of the current lattice.
  std::vector<Vec<D>> positions_by_tag() const { return granflow::positions_by_tag(p_); }

  // Nonaffine displacement since a state at strain `from_strain` with
  // positions `from` (tag order): r - (r0 + (gamma - gamma0) y0 e_x), as the
  // minimum image (a rebuild may have wrapped r by a lattice vector).
  std::vector<Vec<D>> nonaffine_displacement(const std::vector<Vec<D>>& from, double from_strain) const {
    const std::vector<Vec<D>> now = positions_by_tag();
    std::vector<Vec<D>> du(now.size());
    for (std::size_t t = 0; t < now.size(); ++t) {
      Vec<D> affine = from[t];
      affine_shift(affine, strain_ - from_strain);
      du[t] = box_.minimum_image(now[t] - affine);
    }
    return du;
  }

  StateObservables observe(bool with_rattlers) const {
    const ThreadCap cap(threads_);
    return make_observables(p_, box_, list_, sums_, with_rattlers);
  }

  const Particles<D>& particles() const { return p_; }
  const Box<D>& box() const { return box_; }
  const PairList<D>& pair_list() const { return list_; }
  const ContactSums<D>& sums() const { return sums_; }
  double strain() const { return strain_; }

 private:
  ContactSums<D> evaluate() {
    return with_law(kind_, law_, [&](const auto& law) { return energy_and_forces(p_, box_, list_, law); });
  }

  Particles<D> p_;
  Box<D> box_;
  Harmonic law_;
  ContactLawKind kind_;
  PairList<D> list_;
  double strain_;
  ContactSums<D> sums_;
  int threads_ = std::numeric_limits<int>::max();  // the last minimiser's team size
};

}  // namespace granflow::aqs
