// The engine as a minimiser's Objective: U (sum k zeta^2 / 2 for the harmonic
// law, the Hertz energy for Hertz) and its force at fixed strain, from the
// pair list and a velocity-free ContactLaw (forces.hpp).
//
// The minimiser's x holds the continuous positions in tag order. The engine
// keeps its own order, re-sorted at pair-list rebuilds, with positions
// wrapped into the box; image[t] remembers the lattice shift between x and
// the engine's copy of tag t (fixed between rebuilds, since the strain is
// fixed during a minimisation), so evaluate() accepts any x. The rebuild
// test is the list's own displacement test.
#pragma once
#include <algorithm>
#include <cmath>
#include <omp.h>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "forces.hpp"
#include "neighbours.hpp"
#include "objective.hpp"
#include "particles.hpp"

namespace granflow::minimisation {

template <int D, ContactLaw Law = Harmonic>
class EngineObjective final : public Objective {
  static_assert(!Law::uses_velocity, "a minimiser's law is velocity-free");

 public:
  EngineObjective(Particles<D>& p, Box<D>& box, PairList<D>& list, Law law, double strain)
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
    sums_ = energy_and_forces(p_, box_, list_, energy_only(law_));
    for (std::size_t t = 0; t < p_.size(); ++t)
      for (int a = 0; a < D; ++a) force[t * D + a] = p_.force[index_[t]][a];
    return sums_.energy;
  }

  // In place (FIRE): the engine's position, velocity and force arrays, in
  // its order; the pair list's rebuilds re-sort all three alike. The
  // particles' velocities are kept aside and given back by store_arrays().
  bool has_arrays() const override { return true; }

  void load_arrays(std::span<const double> x) override {
    for (std::size_t t = 0; t < p_.size(); ++t)
      for (int a = 0; a < D; ++a) p_.position[index_[t]][a] = x[t * D + a] - image_[t][a];
    saved_velocity_.resize(p_.size());
    for (std::size_t t = 0; t < p_.size(); ++t) {
      saved_velocity_[t] = p_.velocity[index_[t]];
      p_.velocity[index_[t]] = Vec<D>{};
    }
    // x may be anywhere: test at the first call. One slot per thread a team may have.
    since_test_.assign(std::size_t(std::max(1, omp_get_max_threads())), {std::numeric_limits<double>::infinity()});
  }

  Arrays arrays() override { return {flat(p_.position), flat(p_.velocity), flat(p_.force)}; }

  // Every thread adds `moved` (the same value on all: the minimiser's folded
  // sums) to its own copy of the bound, so all take the same decision with
  // no barrier while the bound says no rebuild is possible (nearly every
  // call). Only then must the moves be done everywhere: the exact test and
  // a rebuild are the leader's, between two barriers. With `packed` the
  // minimiser's passes wrote the records (moved_entries) and ended in a
  // barrier, so the force pass starts at its pairs; a rebuild re-sorts the
  // particles, and the records are packed again.
  double evaluate_arrays(const Team& team, double moved, bool with_energy, bool packed) override {
    double& since = since_test_[std::size_t(team.rank())].value;
    since += moved;
    bool records_packed = packed;
    if (might_need_rebuild(since)) {
      team.barrier();  // every thread's moves are done
      if (team.leader()) {
        rebuilt_ = false;
        const double d2 = max_displacement2();
        if (std::isfinite(d2) && list_.needs_rebuild_given(d2, strain_)) {
          rebuild_in_place();
          rebuilt_ = true;
          tested_bound_ = 0;
        } else {
          tested_bound_ = std::sqrt(d2);  // NaN with a non-finite position: tested again next time
        }
      }
      team.barrier();
      since = tested_bound_;  // both rewritten only after the next test's first barrier
      records_packed = records_packed && !rebuilt_;
    } else if (!packed) {
      team.barrier();  // the moves are done before the force pass packs them in its own split
    }
    if (!with_energy) {
      // No pair sums: the kernel's lightest form.
      forces_in_team(team, p_, box_, list_, law_, 0.0, NoFollowUp{}, records_packed, false);
      team.barrier();
      return std::numeric_limits<double>::quiet_NaN();
    }
    forces_in_team(team, p_, box_, list_, energy_only(law_), 0.0, NoFollowUp{}, records_packed, true);
    team.barrier();
    if (team.leader()) sums_ = block_sums_total<D>(list_.force_scratch());
    team.barrier();
    return sums_.energy;
  }

  // The records of particles [begin / D, end / D), the force pass's input.
  void moved_entries(std::size_t begin, std::size_t end) override {
    auto& records = list_.force_scratch().template records_for<Law>();
    for (std::size_t i = begin / D; i < end / D; ++i) pack_particle(p_, std::int64_t(i), records[i]);
  }

  double energy_of_arrays() override {
    sums_ = contact_sums(p_, box_, list_, energy_only(law_), 0.0);
    return sums_.energy;
  }

  void store_arrays(std::span<double> x) override {
    for (std::size_t t = 0; t < p_.size(); ++t) {
      for (int a = 0; a < D; ++a) x[t * D + a] = p_.position[index_[t]][a] + image_[t][a];
      p_.velocity[index_[t]] = saved_velocity_[t];
    }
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

  static std::span<double> flat(std::vector<Vec<D>>& v) { return {v.empty() ? nullptr : &v[0][0], v.size() * D}; }

  // The list's displacement test needs no pass over the particles while the
  // moves since the last exact test, added up (`bound`), cannot have used the
  // skin: the test is monotone in the largest displacement, and this sum bounds it.
  bool might_need_rebuild(double bound) const {
    return !(bound < std::numeric_limits<double>::infinity()) || list_.needs_rebuild_given(bound * bound, strain_);
  }

  // max_i |d_i|^2 (the list's nonaffine displacement); NaN if a position is not finite.
  double max_displacement2() const {
    double m = 0;
    bool finite = true;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      for (int a = 0; a < D; ++a) finite = finite && std::isfinite(p_.position[i][a]);
      m = std::max(m, list_.nonaffine_displacement2(std::int64_t(i), p_.position[i], strain_));
    }
    return finite ? m : std::numeric_limits<double>::quiet_NaN();
  }

  // A rebuild wraps and re-sorts the particles: image_ follows the wrap.
  void rebuild_in_place() {
    std::vector<Vec<D>>& before = scratch_position_;
    before.resize(p_.size());
    for (std::size_t t = 0; t < p_.size(); ++t) before[t] = p_.position[index_[t]] + image_[t];
    list_.rebuild(p_, box_, strain_);
    index_ = p_.index_of_tag();
    for (std::size_t t = 0; t < p_.size(); ++t) image_[t] = before[t] - p_.position[index_[t]];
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
  Law law_;
  double strain_;
  std::vector<std::uint32_t> index_;  // tag -> engine index
  std::vector<Vec<D>> image_;         // x_t - engine position of t
  ContactSums<D> sums_;
  std::vector<Vec<D>> saved_velocity_;    // tag order, while the velocity array is lent
  std::vector<Vec<D>> scratch_position_;  // continuous positions in tag order, at in-place rebuilds
  // Per thread of the team: a bound on the displacement since the last exact
  // test (each thread its own line, so the additions share no cache line).
  struct alignas(64) Bound {
    double value;
  };
  std::vector<Bound> since_test_;
  double tested_bound_ = 0;  // the last exact test's answer, the leader's to write
  bool rebuilt_ = false;     // whether that test rebuilt the list, likewise
};

}  // namespace granflow::minimisation
