// The MD shear driver's state and its velocity-Verlet step, in peculiar
// velocities (SCIENCE.md section 3):
//   sllod:        dr/dt = du + gammadot y e_x,  m d(du)/dt = F - m gammadot du_y e_x
//   affine-remap: x += dgamma y every step, then m d(du)/dt = F (the seed's scheme)
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "box.hpp"
#include "contact.hpp"
#include "forces.hpp"
#include "io/records.hpp"
#include "neighbours.hpp"
#include "observables.hpp"
#include "particles.hpp"

namespace granflow {

enum class ShearScheme { sllod, affine_remap };

struct MdParameters {
  SpringDashpot law;
  double dt = 0.01;
  double gammadot = 0;  // in 1/time (not scaled by t0)
  ShearScheme scheme = ShearScheme::sllod;
  double skin = 0.2;
};

// Thrown when a coordinate, velocity or force is no longer finite.
struct NonFiniteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <int D>
class MdSystem {
 public:
  MdSystem(Particles<D> particles, Box<D> box, MdParameters par)
      : p_(std::move(particles)), box_(box), par_(par), list_(par.skin, 2.0 * max_radius(p_)) {}

  // Builds the pair list and the forces of the current state.
  void start() {
    list_.rebuild(p_, box_, strain_);
    compute_forces(p_, box_, list_, par_.law, par_.gammadot);
  }

  // One step; with_sums also returns the contact sums of the new state's
  // force evaluation (the forces, and so the trajectory, are the same).
  std::optional<ContactSums<D>> advance(bool with_sums) {
    const double h = 0.5 * par_.dt, gd = par_.gammadot, inv_m = 1.0 / p_.mass, dt = par_.dt;
    const std::int64_t n = std::int64_t(p_.size());
    const bool sllod = par_.scheme == ShearScheme::sllod;
    const double dgamma = sllod ? 0.0 : gd * dt;  // the affine remap
    const double new_strain = strain_ + gd * dt;
    Vec<D>* x = p_.position.data();
    Vec<D>* v = p_.velocity.data();
    const Vec<D>* f = p_.force.data();
    PackedParticle* records = list_.force_scratch().particles.data();
    // Kick, drift, the pair kernel's records and the rebuild test in one pass.
    double max_d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
    for (std::int64_t i = 0; i < n; ++i) {
      x[i][0] += dgamma * x[i][1];
      Vec<D> u = v[i];
      if (sllod) u[0] -= h * gd * u[1];
      u += f[i] * (h * inv_m);
      const double y0 = x[i][1];
      x[i] += u * dt;
      if (sllod) x[i][0] += gd * dt * 0.5 * (y0 + x[i][1]);
      v[i] = u;
      pack_particle(p_, i, records[i]);
      max_d2 = std::max(max_d2, list_.nonaffine_displacement2(i, x[i], new_strain));
    }
    strain_ = new_strain;
    box_.offset += gd * dt * box_.L;
    time_ += dt;
    ++step_;
    const bool rebuild = list_.needs_rebuild_given(max_d2, strain_);
    if (rebuild) list_.rebuild(p_, box_, strain_);
    // The second half kick, once particle i's new force is known.
    const auto kick = [this, h, gd, inv_m, sllod](std::int64_t i) {
      Vec<D> u = p_.velocity[i] + p_.force[i] * (h * inv_m);
      if (sllod) u[0] -= h * gd * u[1];
      p_.velocity[i] = u;
    };
    if (!with_sums) {
      compute_forces(p_, box_, list_, par_.law, gd, kick, !rebuild);
      return std::nullopt;
    }
    // The dashpot sums use the half-step velocities the forces were made of,
    // so here the kick waits for them (same arithmetic, same trajectory).
    compute_forces(p_, box_, list_, par_.law, gd, NoFollowUp{}, !rebuild);
    std::optional<ContactSums<D>> sums = contact_sums(p_, box_, list_, par_.law, gd);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) kick(i);
    return sums;
  }

  // Observables of the current state (full-step velocities).
  StateObservables observe() const {
    return make_observables(p_, box_, list_, contact_sums(p_, box_, list_, par_.law, par_.gammadot));
  }

  StateObservables observables_from(const ContactSums<D>& sums) const {
    return make_observables(p_, box_, list_, sums);
  }

  // Internal index of the first particle with a non-finite coordinate,
  // velocity or force, if any.
  std::optional<std::size_t> first_non_finite() const {
    for (std::size_t i = 0; i < p_.size(); ++i)
      for (int a = 0; a < D; ++a)
        if (!std::isfinite(p_.position[i][a]) || !std::isfinite(p_.velocity[i][a]) || !std::isfinite(p_.force[i][a]))
          return i;
    return std::nullopt;
  }

  // Positions (wrapped into the cell of the folded offset) and velocities in tag order.
  Frame frame() const {
    Frame fr;
    fr.step = step_;
    fr.time = time_;
    fr.strain = strain_;
    Box<D> folded = box_;
    folded.offset = box_.wrapped_offset();
    fr.lees_edwards_offset = folded.offset;
    fr.position.assign(p_.size() * D, 0.0);
    fr.velocity.assign(p_.size() * D, 0.0);
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Vec<D> r = folded.wrap(p_.position[i]);
      for (int a = 0; a < D; ++a) {
        fr.position[p_.tag[i] * D + a] = r[a];
        fr.velocity[p_.tag[i] * D + a] = p_.velocity[i][a];
      }
    }
    return fr;
  }

  Checkpoint checkpoint() const {
    Checkpoint c;
    c.dimension = D;
    c.box_length = box_.L;
    c.step = step_;
    c.time = time_;
    c.strain = strain_;
    c.lees_edwards_offset = box_.offset;
    c.tag = p_.tag;
    c.species = p_.species;
    c.radius = p_.radius;
    c.position = flatten(p_.position);
    c.velocity = flatten(p_.velocity);
    c.force = flatten(p_.force);
    c.build_position = flatten(list_.build_position());
    c.build_offset = list_.build_offset();
    c.build_strain = list_.build_strain();
    return c;
  }

  // Continues exactly where checkpoint() left off: same order, same list, same forces.
  static MdSystem from_checkpoint(const Checkpoint& c, MdParameters par) {
    if (c.dimension != D) throw std::runtime_error("checkpoint dimension mismatch");
    Particles<D> p;
    p.resize(c.tag.size());
    p.tag = c.tag;
    p.species = c.species;
    p.radius = c.radius;
    p.position = unflatten(c.position);
    p.velocity = unflatten(c.velocity);
    p.force = unflatten(c.force);
    Box<D> box{c.box_length, c.lees_edwards_offset};
    MdSystem s(std::move(p), box, par);
    s.step_ = c.step;
    s.time_ = c.time;
    s.strain_ = c.strain;
    s.list_.restore(s.p_, unflatten(c.build_position), c.build_offset, c.build_strain, s.box_);
    return s;
  }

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
  void reset_clock() { step_ = 0; time_ = 0; }

  static std::vector<double> flatten(const std::vector<Vec<D>>& v) {
    std::vector<double> out(v.size() * D);
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int a = 0; a < D; ++a) out[i * D + a] = v[i][a];
    return out;
  }
  static std::vector<Vec<D>> unflatten(const std::vector<double>& v) {
    std::vector<Vec<D>> out(v.size() / D);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int a = 0; a < D; ++a) out[i][a] = v[i * D + a];
    return out;
  }

 private:
  static double max_radius(const Particles<D>& p) {
    double r = 0;
    for (double x : p.radius) r = std::max(r, x);
    return r;
  }

  Particles<D> p_;
  Box<D> box_;
  MdParameters par_;
  PairList<D> list_;
  std::int64_t step_ = 0;
  double time_ = 0;
  double strain_ = 0;
};

}  // namespace granflow
