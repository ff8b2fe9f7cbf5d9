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

template <int D>
std::array<double, kImageCodes<D> * D> image_shifts(const Box<D>& box) {
  std::array<double, kImageCodes<D> * D> shift;
  for (int code = 0; code < kImageCodes<D>; ++code) {
    const Vec<D> s = box.shift(image_of_code<D>(code));
    for (int a = 0; a < D; ++a) shift[code * D + a] = s[a];
  }
  return shift;
}

}  // namespace detail

// Forces on every particle from the contact law, for shear rate gammadot
// (which enters the relative velocity of the dashpot). Pass 1 computes every
// stored pair's force independently (branch-free, so the compiler
// vectorises it); pass 2 sums them per particle in list order.
template <int D>
void compute_forces(Particles<D>& p, const Box<D>& box, PairList<D>& list, const SpringDashpot& law,
                    double gammadot) {
  const std::int64_t n = std::int64_t(p.size());
  const double L = box.L, offset = box.offset;
  const std::uint32_t* start = list.start().data();
  const std::uint32_t* entry = list.entries().data();
  const std::uint32_t* first = list.first_members().data();
  Vec<D>* pf = list.pair_force_scratch().data();
  const double* x = p.position.data()->c.data();
  const double* v = p.velocity.data()->c.data();
  const double* rad = p.radius.data();
  const double k = law.stiffness, eta = law.damping;
  const std::int64_t npairs = std::int64_t(list.pair_count());

#pragma omp parallel for simd schedule(static)
  for (std::int64_t q = 0; q < npairs; ++q) {
    const std::uint32_t e = entry[q];
    const std::uint32_t i = first[q], j = PairEntry::index(e);
    const int code = PairEntry::code(e);
    double dr[D];
    double r2 = 0, vdr = 0;
    for (int a = 0; a < D; ++a) {
      double s = PairEntry::image(code, a) * L;
      if (a == 0) s += PairEntry::image(code, 1) * offset;
      dr[a] = x[i * D + a] - x[j * D + a] - s;
      r2 += dr[a] * dr[a];
      vdr += (v[i * D + a] - v[j * D + a]) * dr[a];
    }
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double zeta = rad[i] + rad[j] - r;
    // True relative velocity: peculiar part plus the shear flow across dr.
    const double vn = (vdr + gammadot * dr[1] * dr[0]) * inv_r;
    const double fmag = zeta > 0 ? (k * zeta - eta * vn) * inv_r : 0.0;
    for (int a = 0; a < D; ++a) pf[q][a] = dr[a] * fmag;
  }

  Vec<D>* f = p.force.data();
  const std::uint32_t* rstart = list.reverse_start().data();
  const std::uint32_t* rpair = list.reverse_pairs().data();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec<D> fi{};
    for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) fi += pf[q];
    for (std::uint32_t q = rstart[i]; q < rstart[i + 1]; ++q) fi -= pf[rpair[q]];
    f[i] = fi;
  }
}

// Energy, spring and dashpot virials and contacts of the current state
// (velocities as they are now), without touching the forces.
template <int D>
ContactSums<D> contact_sums(const Particles<D>& p, const Box<D>& box, const PairList<D>& list,
                            const SpringDashpot& law, double gammadot) {
  const std::int64_t n = std::int64_t(p.size());
  const auto shift = detail::image_shifts(box);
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
        Vec<D> dr = p.position[i] - p.position[j];
        for (int a = 0; a < D; ++a) dr[a] -= shift[PairEntry::code(e) * D + a];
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
