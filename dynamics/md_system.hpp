// The MD shear driver's state and its velocity-Verlet step, in peculiar
// velocities (docs/physics.md section 3):
//   sllod:        dr/dt = du + gammadot y e_x,  m d(du)/dt = F - m gammadot du_y e_x
//   affine-remap: x += dgamma y every step, then m d(du)/dt = F (the seed's scheme)
#pragma once
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "box.hpp"
#include "contact.hpp"
#include "forces.hpp"
#include "errors.hpp"
#include "neighbours.hpp"
#include "observables.hpp"
#include "particles.hpp"
#include "shear.hpp"
#include "shear_scheme.hpp"

namespace granflow::dynamics {

struct MdParameters {
  SpringDashpot law;  // k and eta; the law itself is contact_law's form of them
  double dt = 0.01;
  double gammadot = 0;  // in 1/time (not scaled by t0)
  ShearScheme scheme = ShearScheme::sllod;
  double skin = 0.2;
  ContactLawKind contact_law = ContactLawKind::linear;  // contact.law
};

template <int D>
class MdSystem {
 public:
  MdSystem(Particles<D> particles, Box<D> box, MdParameters par)
      : p_(std::move(particles)), box_(box), par_(par), list_(par.skin, 2.0 * max_radius(p_)) {}

  // Builds the pair list and the forces of the current state; their contact
  // sums are those of the run's first frame.
  ContactSums<D> start() {
    list_.rebuild(p_, box_, strain_);
    ContactSums<D> sums;
    with_law(par_.contact_law, par_.law,
             [&](const auto& law) { compute_forces(p_, box_, list_, law, par_.gammadot, NoFollowUp{}, false, &sums); });
    return sums;
  }

  // One step; with_sums also returns the contact sums of the new state's
  // force evaluation, made in the same pass from the velocities the forces
  // were made of (the forces, and so the trajectory, are the same).
  std::optional<ContactSums<D>> advance(bool with_sums) {
    const double h = 0.5 * par_.dt, gd = par_.gammadot, inv_m = 1.0 / p_.mass, dt = par_.dt;
    const std::int64_t n = std::int64_t(p_.size());
    const bool sllod = par_.scheme == ShearScheme::sllod;
    const double dgamma = sllod ? 0.0 : gd * dt;  // the affine remap
    const double new_strain = strain_ + gd * dt;
    Vec<D>* x = p_.position.data();
    Vec<D>* v = p_.velocity.data();
    const Vec<D>* f = p_.force.data();
    std::vector<PackedParticle>& packed = list_.force_scratch().particles;
    if (packed.size() != p_.size()) packed.resize(p_.size());  // a restored list has none yet
    const DriftArrays arrays{x, v, f, p_.radius.data(), packed.data(), list_.build_position().data()};
    const DriftConstants c{h, gd, inv_m, dt, dgamma, new_strain - list_.build_strain()};
    strain_ = new_strain;
    box_.offset += gd * dt * box_.L;
    time_ += dt;
    ++step_;
    // The second half kick, once particle i's new force is known.
    const auto kick = [this, h, gd, inv_m, sllod](std::int64_t i) {
      Vec<D> u = p_.velocity[i] + p_.force[i] * (h * inv_m);
      if (sllod) u[0] -= h * gd * u[1];
      p_.velocity[i] = u;
    };
    // One team for the drift and, unless the list must be rebuilt (whose
    // build runs its own threads), the force pass: one region a step.
    slots_.resize(std::size_t(std::max(1, omp_get_max_threads())));  // a team is at most this large
    bool rebuild = false;
    if (with_sums) {
      kinetic_blocks_.resize(kinetic_blocks(p_.size()));
      kinetic_made_.assign(kinetic_blocks_.size(), 0);
    }
    run_team([&](const Team& team) {
      Slot mine;
      const auto [begin, end] = next_force_share(team, list_, n);
      if (sllod)
        drift<true>(arrays, c, begin, end, mine);
      else
        drift<false>(arrays, c, begin, end, mine);
      slots_[team.rank()] = mine;
      team.barrier();
      double max_d2 = 0;
      bool non_finite = false;
      for (int t = 0; t < team.size(); ++t) {
        max_d2 = std::max(max_d2, slots_[t].max_d2);
        non_finite = non_finite || slots_[t].non_finite;
      }
      // A non-finite position forces the rebuild, whose check names the particle.
      const bool rebuild_now = non_finite || list_.needs_rebuild_given(max_d2, strain_);
      if (team.leader()) rebuild = rebuild_now;
      if (rebuild_now) return;
      with_law(par_.contact_law, par_.law,
               [&](const auto& law) { forces_in_team(team, p_, box_, list_, law, gd, kick, true, with_sums); });
      if (!with_sums) return;
      // The kinetic sums of the kicked velocities: the blocks inside this
      // thread's share of the pass (next_force_share gave it, for the drift),
      // which it kicked itself, so no barrier (on a VM with
      // OMP_WAIT_POLICY=passive one cost a futex wake on every sample); a
      // block split between two shares is made after the region.
      const std::size_t kb = kKineticBlock;
      for (std::size_t b = (std::size_t(begin) + kb - 1) / kb; b < kinetic_blocks_.size(); ++b) {
        if (std::min(p_.size(), (b + 1) * kb) > std::size_t(end)) break;
        kinetic_blocks_[b] = kinetic_block(p_, b);
        kinetic_made_[b] = 1;
      }
    });
    if (rebuild) {
      list_.rebuild(p_, box_, strain_);
      ContactSums<D> sums;
      with_law(par_.contact_law, par_.law, [&](const auto& law) {
        compute_forces(p_, box_, list_, law, gd, kick, false, with_sums ? &sums : nullptr);
      });
      if (!with_sums) return std::nullopt;
      kinetic_ = kinetic_sums(p_);
      kinetic_step_ = step_;
      return sums;
    }
    if (!with_sums) return std::nullopt;
    kinetic_ = KineticSums<D>{};
    for (std::size_t b = 0; b < kinetic_blocks_.size(); ++b) {
      if (!kinetic_made_[b]) kinetic_blocks_[b] = kinetic_block(p_, b);
      kinetic_.add(kinetic_blocks_[b]);
    }
    kinetic_step_ = step_;
    return block_sums_total<D>(list_.force_scratch());
  }

  // Observables of the current state (full-step velocities), computed afresh.
  StateObservables observe() const {
    const ContactSums<D> sums = with_law(
        par_.contact_law, par_.law, [&](const auto& law) { return contact_sums(p_, box_, list_, law, par_.gammadot); });
    return make_observables(p_, box_, list_, sums);
  }

  // Observables from the sums of a force evaluation of this state.
  StateObservables observables_from(const ContactSums<D>& sums, bool with_rattlers) const {
    const KineticSums<D> kinetic = kinetic_step_ == step_ ? kinetic_ : kinetic_sums(p_);
    return make_observables(p_, box_, list_, sums, with_rattlers, &kinetic);
  }

  // Internal index of the first particle with a non-finite coordinate,
  // velocity or force, if any.
  std::optional<std::size_t> first_non_finite() const { return granflow::first_non_finite(p_); }

  // Continues a checkpointed run exactly: the clocks, and the pair list as
  // it was built (same order, same list).
  void restore(std::int64_t step, double time, double strain, const std::vector<Vec<D>>& build_position,
               double build_offset, double build_strain) {
    step_ = step;
    time_ = time;
    strain_ = strain;
    list_.restore(p_, build_position, build_offset, build_strain, box_);
  }

  // A run started from a file continues its strain.
  void set_strain(double strain) { strain_ = strain; }

  const Particles<D>& particles() const { return p_; }
  Particles<D>& particles() { return p_; }
  const Box<D>& box() const { return box_; }
  const PairList<D>& pair_list() const { return list_; }
  const MdParameters& parameters() const { return par_; }
  void set_gammadot(double gd) { par_.gammadot = gd; }
  std::int64_t step() const { return step_; }
  double time() const { return time_; }
  double strain() const { return strain_; }
  // Restarts the clocks (after the relaxation that precedes a shear run).
  void reset_clock() {
    step_ = 0;
    time_ = 0;
  }

 private:
  // A thread's part of the rebuild test, on a cache line of its own.
  struct alignas(64) Slot {
    double max_d2 = 0;
    bool non_finite = false;
  };

  // What the drift reads and writes; no two alias (restrict lets the
  // compiler keep each particle's values in registers across the stores).
  struct DriftArrays {
    Vec<D>* __restrict x;
    Vec<D>* __restrict v;
    const Vec<D>* __restrict f;
    const double* __restrict radius;
    PackedParticle* __restrict records;
    const Vec<D>* __restrict build_position;
  };
  struct DriftConstants {
    double h, gd, inv_m, dt, dgamma;
    double strain_since_build;  // of the new positions
  };

  // Particles [begin, end): the affine remap, the first half kick, the
  // drift, the pair kernel's records, and the largest |d_i|^2 since the
  // list's build into `slot`.
  template <bool kSllod>
  static void drift(const DriftArrays& a, const DriftConstants& c, std::int64_t begin, std::int64_t end, Slot& slot) {
    for (std::int64_t i = begin; i < end; ++i) {
      Vec<D> r = a.x[i];
      affine_shift(r, c.dgamma);
      Vec<D> u = a.v[i];
      if constexpr (kSllod) u[0] -= c.h * c.gd * u[1];
      u += a.f[i] * (c.h * c.inv_m);
      const double y0 = r[1];
      r += u * c.dt;
      if constexpr (kSllod) r[0] += c.gd * c.dt * 0.5 * (y0 + r[1]);
      a.x[i] = r;
      a.v[i] = u;
      pack_record<D>(r, u, a.radius[i], a.records[i]);  // the radius too: a restored list's records start empty
      const double d2 = nonaffine_displacement2(r, a.build_position[i], c.strain_since_build);
      slot.max_d2 = std::max(slot.max_d2, d2);
      slot.non_finite = slot.non_finite || !std::isfinite(d2);  // std::max drops a NaN
    }
  }

  Particles<D> p_;
  Box<D> box_;
  MdParameters par_;
  PairList<D> list_;
  std::int64_t step_ = 0;
  double time_ = 0;
  double strain_ = 0;
  std::vector<Slot> slots_;
  std::vector<KineticSums<D>> kinetic_blocks_;  // made by the team of a step with sums
  std::vector<std::uint8_t> kinetic_made_;      // which of them the team made
  KineticSums<D> kinetic_;                      // their total, of the state at kinetic_step_
  std::int64_t kinetic_step_ = -1;
};

}  // namespace granflow::dynamics
