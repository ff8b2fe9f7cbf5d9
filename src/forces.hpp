// Force (and, on request, energy and virial) evaluation: positions and
// velocities in, forces out; no integrator inside, so MD and minimisers
// share it.
//
// Determinism: pair forces are computed once per pair (half list) and the
// force on i is summed in a fixed order, first over i's own pairs, then over
// the pairs where i is the partner (read back from a per-pair buffer). The
// order depends only on the pair list, never on the thread count.
#pragma once
#include <omp.h>

#include <array>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "neighbours.hpp"
#include "pair_kernel.hpp"
#include "particles.hpp"

namespace granflow {

// Contact sums of one evaluation. Virials are sum over pairs of
// r_ij,a f_ij,b, split into the spring and dashpot parts.
template <int D>
struct ContactSums {
  double energy = 0;
  std::array<double, D * D> virial_elastic{};
  std::array<double, D * D> virial_damping{};
  std::int64_t contacts = 0;
  std::vector<std::uint8_t> in_contact;  // per stored pair, for rattler analysis

  void add(const ContactSums& o) {
    energy += o.energy;
    for (int k = 0; k < D * D; ++k) { virial_elastic[k] += o.virial_elastic[k]; virial_damping[k] += o.virial_damping[k]; }
    contacts += o.contacts;
  }
};

namespace detail {

// Blocks of fixed size make per-block partial sums, added in block order:
// the totals are identical for any thread count.
constexpr std::int64_t kSumBlock = 512;

}  // namespace detail

// Writes particle i's record for the pair kernel.
template <int D>
inline void pack_particle(const Particles<D>& p, std::int64_t i, PackedParticle& r) {
  r.x = p.position[i][0]; r.y = p.position[i][1]; r.z = D == 3 ? p.position[i][D - 1] : 0.0;
  r.radius = p.radius[i];
  r.vx = p.velocity[i][0]; r.vy = p.velocity[i][1]; r.vz = D == 3 ? p.velocity[i][D - 1] : 0.0;
  r.unused = 0.0;
}

struct NoFollowUp {
  void operator()(std::int64_t) const {}
};

// Forces on every particle from the contact law, for shear rate gammadot
// (which enters the relative velocity of the dashpot). Pass 1 computes every
// stored pair's force independently (pair_kernel.hpp); pass 2 sums them per
// particle in list order: own pairs, then the pairs where it is the partner.
// follow_up(i) runs as soon as particle i's force is final (the integrator's
// half kick), and records_packed says the caller already packed the records.
template <int D, class FollowUp = NoFollowUp>
void compute_forces(Particles<D>& p, const Box<D>& box, PairList<D>& list, const SpringDashpot& law,
                    double gammadot, FollowUp&& follow_up = {}, bool records_packed = false) {
  const std::int64_t n = std::int64_t(p.size());
  const std::int64_t npairs = std::int64_t(list.pair_count());
  ForceScratch& scratch = list.force_scratch();
  PackedParticle* packed = scratch.particles.data();
  PairKernelInput in{packed, list.entries().data(), list.first_members().data(), 0, npairs,
                     box.L, box.offset, law.stiffness, law.damping, gammadot};
  const PairForces out{scratch.fx.data(), scratch.fy.data(), scratch.fz.data()};
  // Each thread takes a contiguous range of whole 8-pair SIMD blocks; which
  // thread computes a pair never changes its value.
  const std::int64_t nblocks = (npairs + 7) / 8;
#pragma omp parallel
  {
    if (!records_packed) {
#pragma omp for schedule(static)
      for (std::int64_t i = 0; i < n; ++i) pack_particle(p, i, packed[i]);
    }
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      PairKernelInput part = in;
      part.begin = std::min(npairs, nblocks * t / nt * 8);
      part.end = std::min(npairs, nblocks * (t + 1) / nt * 8);
#pragma omp barrier
      pair_forces<D>(part, out);
#pragma omp barrier
    }
    const std::uint32_t* start = list.start().data();
    const std::uint32_t* rstart = list.reverse_start().data();
    const std::uint32_t* rpair = list.reverse_pairs().data();
    const double* fx = out.fx; const double* fy = out.fy; const double* fz = out.fz;
    Vec<D>* f = p.force.data();
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      double s[3] = {0, 0, 0};
      for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) { s[0] += fx[q]; s[1] += fy[q]; s[2] += fz[q]; }
      for (std::uint32_t q = rstart[i]; q < rstart[i + 1]; ++q) {
        const std::uint32_t k = rpair[q];
        s[0] -= fx[k]; s[1] -= fy[k]; s[2] -= fz[k];
      }
      for (int a = 0; a < D; ++a) f[i][a] = s[a];
      follow_up(i);
    }
  }
}

// Energy, spring and dashpot virials and contacts of the current state
// (velocities as they are now), without touching the forces.
template <int D>
ContactSums<D> contact_sums(const Particles<D>& p, const Box<D>& box, const PairList<D>& list,
                            const SpringDashpot& law, double gammadot) {
  const std::int64_t n = std::int64_t(p.size());
  const auto shift = image_shift_table(box);
  const auto& start = list.start();
  const auto& entry = list.entries();
  ContactSums<D> sums;
  sums.in_contact.assign(entry.size(), 0);
  const std::int64_t nblocks = (n + detail::kSumBlock - 1) / detail::kSumBlock;
  std::vector<ContactSums<D>> block_sums(nblocks);
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < nblocks; ++b) {
    ContactSums<D>& acc = block_sums[b];
    const std::int64_t hi = std::min(n, (b + 1) * detail::kSumBlock);
    for (std::int64_t i = b * detail::kSumBlock; i < hi; ++i)
      for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
        const std::uint32_t e = entry[q];
        const std::uint32_t j = PairEntry::index(e);
        const Vec<D> dr = p.position[i] - p.position[j] - shift[PairEntry::code(e)];
        const double r = std::sqrt(norm2(dr));
        const double zeta = p.radius[i] + p.radius[j] - r;
        if (!(zeta > 0)) continue;
        const double vn = (dot(p.velocity[i] - p.velocity[j], dr) + gammadot * dr[1] * dr[0]) / r;
        const double f_el = law.elastic(zeta), f_d = law.dashpot(vn);
        acc.energy += law.energy(zeta);
        for (int a = 0; a < D; ++a)
          for (int c = 0; c < D; ++c) {
            acc.virial_elastic[a * D + c] += dr[a] * dr[c] * (f_el / r);
            acc.virial_damping[a * D + c] += dr[a] * dr[c] * (f_d / r);
          }
        ++acc.contacts;
        sums.in_contact[q] = 1;
      }
  }
  for (const auto& bs : block_sums) sums.add(bs);
  return sums;
}

}  // namespace granflow
