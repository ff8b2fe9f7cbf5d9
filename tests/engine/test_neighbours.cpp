// Correctness of the Lees-Edwards pair list (src/neighbours.hpp) and of the
// box helpers it relies on (src/box.hpp), checked against brute force.
//
// The reference throughout is an O(N^2) search over every pair i < j and
// every lattice image n in [-2, 2]^d, with the separation formed exactly as
// the engine forms it (r_i - r_j - box.shift(n)). A contact is a pair with
// |r_i - r_j - shift(n)| < R_i + R_j; a contact is "missed" when the list
// does not hold (i, j, n) with that same image n.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "dynamics/md_system.hpp"
#include "neighbours.hpp"
#include "packing.hpp"
#include "particles.hpp"

namespace granflow {
namespace {

constexpr double kRatio = 1.4;  // R_L / R_S, the project default
constexpr double kSkin = 0.2;   // the project default md.skin

// ---------------------------------------------------------------------------
// Reference machinery

// One (i, j, image) triple packed into 64 bits: i in bits 40.., j in 12..39,
// image components (each in [-4, 3]) in the low 3 d bits.
template <int D>
std::uint64_t pair_key(std::uint32_t i, std::uint32_t j, const Image<D>& n) {
  std::uint64_t img = 0;
  for (int a = D - 1; a >= 0; --a) img = img * 8 + std::uint64_t(n[a] + 4);
  return (std::uint64_t(i) << 40) | (std::uint64_t(j) << 12) | img;
}

inline std::uint64_t unordered_key(std::uint32_t i, std::uint32_t j) {
  if (i > j) std::swap(i, j);
  return (std::uint64_t(i) << 32) | j;
}

template <int D>
std::string image_string(const Image<D>& n) {
  std::ostringstream s;
  s << "(";
  for (int a = 0; a < D; ++a) s << (a ? "," : "") << n[a];
  s << ")";
  return s.str();
}

template <int D>
struct BrutePair {
  std::uint32_t i, j;
  Image<D> n;
  double r;
};

// The 3^d images with components in {-1, 0, 1} (independent of how the
// engine encodes them).
template <int D>
std::vector<Image<D>> unit_images() {
  std::vector<Image<D>> out;
  const int total = D == 3 ? 27 : 9;
  for (int k = 0; k < total; ++k) {
    Image<D> n;
    int r = k;
    for (int a = 0; a < D; ++a) {
      n[a] = r % 3 - 1;
      r /= 3;
    }
    out.push_back(n);
  }
  return out;
}

// Every pair i < j and image n in [-2, 2]^d with |r_i - r_j - shift(n)| <
// R_i + R_j + extra. Images are pruned per axis (a component alone already
// at or beyond the cut-off cannot give a shorter vector), which leaves the
// result exact. [-2, 2]^d is complete as long as every particle's
// fractional coordinates lie in (-0.5, 1.5): see assert_near_primary_cell.
// (An O(N^2) loop, independent of any cell logic.)
template <int D>
std::vector<BrutePair<D>> brute_force_pairs(const Particles<D>& p, const Box<D>& box, double extra = 0.0) {
  std::vector<BrutePair<D>> out;
  const std::size_t N = p.size();
  const double L = box.L;
  constexpr int zmax = D == 3 ? 2 : 0;
  for (std::uint32_t i = 0; i < N; ++i) {
    for (std::uint32_t j = i + 1; j < N; ++j) {
      const Vec<D> d = p.position[i] - p.position[j];
      const double c = p.radius[i] + p.radius[j] + extra;
      const double prune = c * (1 + 1e-9);
      // Exact early exit: no image can be closer along y (or z) than the
      // nearest one, so if that alone is beyond the cut-off, no image is
      // in range. Most pairs stop here.
      if (std::abs(d[1] - L * std::nearbyint(d[1] / L)) >= prune) continue;
      if constexpr (D == 3)
        if (std::abs(d[2] - L * std::nearbyint(d[2] / L)) >= prune) continue;
      for (int ny = -2; ny <= 2; ++ny) {
        if (std::abs(d[1] - ny * L) >= prune) continue;
        for (int nz = -zmax; nz <= zmax; ++nz) {
          if constexpr (D == 3)
            if (std::abs(d[2] - nz * L) >= prune) continue;
          for (int nx = -2; nx <= 2; ++nx) {
            if (std::abs(d[0] - ny * box.offset - nx * L) >= prune) continue;
            Image<D> n{};
            n[0] = nx;
            n[1] = ny;
            if constexpr (D == 3) n[2] = nz;
            const Vec<D> dr = p.position[i] - p.position[j] - box.shift(n);
            const double r2 = norm2(dr);
            if (r2 < c * c) out.push_back({i, j, n, std::sqrt(r2)});
          }
        }
      }
    }
  }
  return out;
}

// The brute-force image range [-2, 2]^d is complete when fractional
// coordinates stay within (-0.5, 1.5) (differences within (-2, 2), contacts
// shorter than a quarter of any face distance).
template <int D>
void assert_near_primary_cell(const Particles<D>& p, const Box<D>& box) {
  for (int m = 0; m < D; ++m) ASSERT_LT(2.5 * (2 * kRatio * kSmallRadius), box.face_distance(m));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<D> s = box.fractional(p.position[i]);
    for (int a = 0; a < D; ++a) {
      ASSERT_GT(s[a], -0.5) << "particle " << i << " too far outside the cell for the brute-force image range";
      ASSERT_LT(s[a], 1.5) << "particle " << i << " too far outside the cell for the brute-force image range";
    }
  }
}

// The stored list read back as (i, j, image) keys, with structural checks.
struct ListContents {
  std::unordered_set<std::uint64_t> keys;
  std::size_t duplicate_entries = 0;  // same (i, j, image) stored twice
  std::size_t duplicate_pairs = 0;    // same (i, j) stored with two images
  std::vector<std::string> errors;    // broken invariants
};

template <int D>
ListContents read_list(const PairList<D>& list, std::size_t N) {
  ListContents c;
  const auto& start = list.start();
  const auto& entries = list.entries();
  auto fail = [&](const std::string& s) {
    if (c.errors.size() < 5) c.errors.push_back(s);
  };
  if (start.size() != N + 1) {
    fail("start().size() != N + 1");
    return c;
  }
  if (start[0] != 0 || start[N] != entries.size()) fail("start() does not span entries()");
  if (list.pair_count() != entries.size()) fail("pair_count() != entries().size()");
  std::unordered_set<std::uint64_t> pairs;
  for (std::uint32_t i = 0; i < N; ++i) {
    if (start[i + 1] < start[i]) {
      fail("start() not monotone");
      continue;
    }
    for (std::uint32_t q = start[i]; q < start[i + 1] && q < entries.size(); ++q) {
      const std::uint32_t e = entries[q];
      const std::uint32_t j = PairEntry::index(e);
      const int code = PairEntry::code(e);
      if (j <= i || j >= N)
        fail("entry " + std::to_string(q) + " has partner " + std::to_string(j) + " for i = " + std::to_string(i));
      const Image<D> n = image_of_code<D>(code);
      bool valid = code >= 0 && code < kImageCodes<D> && image_code<D>(n) == code;
      for (int a = 0; a < D; ++a) valid = valid && std::abs(n[a]) <= 1;
      if (!valid) {
        fail("entry " + std::to_string(q) + " has image code " + std::to_string(code));
        continue;
      }
      if (!c.keys.insert(pair_key<D>(i, j, n)).second) ++c.duplicate_entries;
      if (!pairs.insert(unordered_key(i, j)).second) ++c.duplicate_pairs;
    }
  }
  return c;
}

struct MissReport {
  std::size_t contacts = 0;
  std::size_t missed = 0;
  std::string first_miss;
};

// Brute-force contacts of the current state that the list does not hold
// with the same image.
template <int D>
MissReport missed_contacts(const Particles<D>& p, const Box<D>& box, const ListContents& list) {
  MissReport rep;
  for (const auto& c : brute_force_pairs(p, box)) {
    ++rep.contacts;
    if (!list.keys.count(pair_key<D>(c.i, c.j, c.n))) {
      if (rep.missed == 0) {
        std::ostringstream s;
        s << "pair (" << c.i << ", " << c.j << ") image " << image_string<D>(c.n) << " at r = " << c.r
          << " < R_i + R_j = " << p.radius[c.i] + p.radius[c.j];
        rep.first_miss = s.str();
      }
      ++rep.missed;
    }
  }
  return rep;
}

template <int D>
Particles<D> dense_mixture(std::int64_t n, double phi, std::uint64_t seed, Box<D>& box) {
  box.L = box_length_for<D>(n, kRatio, phi);
  return random_mixture<D>(n, kRatio, box, seed);
}

// ---------------------------------------------------------------------------
// (a) Pair list vs brute force over a long, strongly sheared MD run.
//
// Tolerance: none. A missed contact is a missed force: the list must hold
// every (i, j, image) with r_ij < R_i + R_j exactly, and nothing twice.
// The shear rate is large (strain 0.005 per step, gammadot t0 ~ 0.02) so
// that the offset sweeps through +-L/2 more than four times in the run; the
// test asserts that offset flips, rebuilds and steps with the unfolded
// offset |delta| > L/2 between builds all actually happened.

template <int D>
void check_sheared_run(std::int64_t n, double phi, ShearScheme scheme, std::uint64_t seed, int steps) {
  Box<D> box{1.0, 0.0};
  Particles<D> p = dense_mixture<D>(n, phi, seed, box);
  const double L = box.L;
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50.0;
  const double strain_per_step = 0.005;
  par.gammadot = strain_per_step / par.dt;
  par.scheme = scheme;
  par.skin = kSkin;
  dynamics::MdSystem<D> sys(p, box, par);
  sys.start();

  int flips = 0, wrapped_sign_changes = 0, unfolded_checks = 0, checks = 0;
  std::size_t contacts = 0, missed = 0, dup_entries = 0, dup_pairs = 0, broken = 0;
  std::string first_miss, first_error;
  double prev_wrapped = sys.box().wrapped_offset();
  const std::int64_t builds0 = sys.pair_list().builds();
  for (int step = 1; step <= steps; ++step) {
    const double before = sys.box().offset;
    sys.advance(false);
    const double expected = before + par.gammadot * par.dt * L;  // the engine's own increment
    const double now = sys.box().offset;
    // 1e-9 L: the engine may contract its increment into an fma, a
    // last-bit difference; a fold changes the offset by a whole L.
    if (std::abs(now - expected) > 1e-9 * L) {
      // Only a fold at a rebuild may change the offset otherwise: by -L (+L).
      ASSERT_NEAR(std::abs(now - expected), L, 1e-9 * L) << "offset jumped by something other than L at step " << step;
      ++flips;
    }
    const double w = sys.box().wrapped_offset();
    if ((w < 0) != (prev_wrapped < 0)) ++wrapped_sign_changes;
    prev_wrapped = w;
    if (std::abs(now) >= 0.5 * L) ++unfolded_checks;

    ASSERT_NO_FATAL_FAILURE(assert_near_primary_cell(sys.particles(), sys.box()));
    const ListContents list = read_list(sys.pair_list(), sys.particles().size());
    const MissReport rep = missed_contacts(sys.particles(), sys.box(), list);
    ++checks;
    contacts += rep.contacts;
    dup_entries += list.duplicate_entries;
    dup_pairs += list.duplicate_pairs;
    broken += list.errors.size();
    if (rep.missed && first_miss.empty()) first_miss = "step " + std::to_string(step) + ": " + rep.first_miss;
    if (!list.errors.empty() && first_error.empty())
      first_error = "step " + std::to_string(step) + ": " + list.errors[0];
    missed += rep.missed;
  }
  const std::int64_t builds = sys.pair_list().builds() - builds0;
  const double total_strain = sys.strain();
  std::cout << "[          ] D=" << D << " N=" << n << " L=" << L << " strain " << total_strain << ": " << checks
            << " checks, " << contacts << " contacts checked, " << builds << " rebuilds, " << flips << " flips, "
            << wrapped_sign_changes << " wrapped-offset sign changes, " << unfolded_checks
            << " checks with |offset| >= L/2\n";
  EXPECT_EQ(missed, 0u) << "first: " << first_miss;
  EXPECT_EQ(dup_entries, 0u);
  EXPECT_EQ(dup_pairs, 0u);
  EXPECT_EQ(broken, 0u) << first_error;
  // The run must exercise what it is meant to test.
  EXPECT_GE(flips, 4) << "offset crossed L/2 at strains 0.5, 1.5, 2.5, 3.5";
  EXPECT_GE(wrapped_sign_changes, 8);
  EXPECT_GE(builds, 40);
  EXPECT_GT(unfolded_checks, 0) << "no step ran with the unfolded offset between a crossing and the next build";
  EXPECT_GT(contacts, std::size_t(checks) * std::size_t(n) / 4) << "too few contacts for a dense packing";
}

TEST(PairListSheared, NoMissedContacts3DSllod) { check_sheared_run<3>(800, 0.64, ShearScheme::sllod, 11, 900); }
TEST(PairListSheared, NoMissedContacts3DAffineRemap) {
  check_sheared_run<3>(800, 0.64, ShearScheme::affine_remap, 12, 900);
}
TEST(PairListSheared, NoMissedContacts2DSllod) { check_sheared_run<2>(500, 0.84, ShearScheme::sllod, 13, 900); }
TEST(PairListSheared, NoMissedContacts2DAffineRemap) {
  check_sheared_run<2>(500, 0.84, ShearScheme::affine_remap, 14, 900);
}

// ---------------------------------------------------------------------------
// (b) Negative control: a plain rectangular cell list with ordinary periodic
// wrapping in x, y (and z) -- no Lees-Edwards shift across the y boundary --
// misses contacts of a sheared state, while PairList misses none.
//
// Tolerance: none; counts of missed pairs. The naive search is also run at
// offset 0, where it must be exact: that shows its misses at delta = L/3
// come from ignoring the offset, not from a bug in the naive code.

template <int D>
std::unordered_set<std::uint64_t> naive_periodic_contacts(const Particles<D>& p, double L) {
  const double cutoff = 2 * kRatio * kSmallRadius;
  const int nc = int(L / cutoff);
  EXPECT_GE(nc, 3);
  std::vector<Vec<D>> w(p.size());
  std::vector<std::vector<std::uint32_t>> cells(std::size_t(std::pow(nc, D)));
  auto cell_index = [&](const Image<D>& k) {
    int c = 0;
    for (int a = D - 1; a >= 0; --a) c = c * nc + ((k[a] % nc) + nc) % nc;
    return c;
  };
  std::vector<Image<D>> cell_of(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (int a = 0; a < D; ++a) {
      w[i][a] = p.position[i][a] - L * std::floor(p.position[i][a] / L);
      cell_of[i][a] = std::min(nc - 1, int(w[i][a] / L * nc));
    }
    cells[cell_index(cell_of[i])].push_back(i);
  }
  std::unordered_set<std::uint64_t> found;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (const Image<D>& off : unit_images<D>()) {
      Image<D> k;
      for (int a = 0; a < D; ++a) k[a] = cell_of[i][a] + off[a];
      for (std::uint32_t j : cells[cell_index(k)]) {
        if (j <= i) continue;
        Vec<D> d = w[i] - w[j];
        for (int a = 0; a < D; ++a) d[a] -= L * std::nearbyint(d[a] / L);  // ordinary periodic image
        const double c = p.radius[i] + p.radius[j];
        if (norm2(d) < c * c) found.insert(unordered_key(i, j));
      }
    }
  }
  return found;
}

template <int D>
std::size_t naive_misses(const Particles<D>& p, const Box<D>& box) {
  const auto found = naive_periodic_contacts(p, box.L);
  std::size_t missed = 0;
  for (const auto& c : brute_force_pairs(p, box))
    if (!found.count(unordered_key(c.i, c.j))) ++missed;
  return missed;
}

// Real list built through rebuild (fold, wrap, sort) on a copy.
template <int D>
MissReport pair_list_misses(Particles<D> p, Box<D> box, ListContents* out = nullptr) {
  PairList<D> list(kSkin, 2 * kRatio * kSmallRadius);
  list.rebuild(p, box, 0.0);
  ListContents c = read_list(list, p.size());
  MissReport rep = missed_contacts(p, box, c);
  if (out) *out = std::move(c);
  return rep;
}

template <int D>
void check_naive_stencil(std::int64_t n, double phi, std::uint64_t seed) {
  Box<D> box{1.0, 0.0};
  Particles<D> p = dense_mixture<D>(n, phi, seed, box);
  const double L = box.L;

  // Control: unsheared, the naive search is exact.
  EXPECT_EQ(naive_misses(p, box), 0u) << "the naive reference itself is broken";

  for (double frac : {1.0 / 3.0, -1.0 / 3.0, 0.49, -0.5}) {
    Box<D> sheared{L, frac * L};
    Particles<D> q = p;
    for (auto& r : q.position) r = sheared.wrap(r);
    const std::size_t cross = [&] {
      std::size_t k = 0;
      for (const auto& c : brute_force_pairs(q, sheared)) k += c.n[1] != 0;
      return k;
    }();
    const std::size_t naive = naive_misses(q, sheared);
    std::cout << "[          ] D=" << D << " offset " << frac << " L: " << cross
              << " contacts across the y boundary, naive stencil misses " << naive << "\n";
    EXPECT_GE(naive, 1u) << "offset " << frac << " L: the naive stencil should miss contacts across the shear boundary";
    ListContents c;
    const MissReport rep = pair_list_misses(q, sheared, &c);
    EXPECT_GT(rep.contacts, 0u);
    EXPECT_EQ(rep.missed, 0u) << "offset " << frac << " L: " << rep.first_miss;
    EXPECT_EQ(c.duplicate_entries + c.duplicate_pairs, 0u);
  }

  // build() with a continuous (unfolded) offset beyond L/2, as between builds.
  for (double frac : {0.6, -0.62}) {
    Box<D> sheared{L, frac * L};
    Particles<D> q = p;
    for (auto& r : q.position) r = sheared.wrap(r);
    PairList<D> list(kSkin, 2 * kRatio * kSmallRadius);
    list.build(q, sheared, 0.0);
    const MissReport rep = missed_contacts(q, sheared, read_list(list, q.size()));
    EXPECT_EQ(rep.missed, 0u) << "build() at unfolded offset " << frac << " L: " << rep.first_miss;
  }
}

TEST(PairListNaiveStencil, IgnoringOffsetMissesContacts3D) { check_naive_stencil<3>(800, 0.64, 21); }
TEST(PairListNaiveStencil, IgnoringOffsetMissesContacts2D) { check_naive_stencil<2>(500, 0.84, 22); }

// The list (entries, start, first members, reverse index) does not depend
// on the thread count: 1, 2 and 3 threads (3 on 2 cores changes the split of
// i between threads). Tolerance: none, integer arrays compared exactly.
template <int D>
void check_list_thread_independent(std::int64_t n, double phi, std::uint64_t seed) {
  Box<D> box{1.0, 0.0};
  Particles<D> p = dense_mixture<D>(n, phi, seed, box);
  box.offset = 0.3 * box.L;
  for (auto& r : p.position) r = box.wrap(r);
  const int saved = omp_get_max_threads();
  PairList<D> ref(kSkin, 2 * kRatio * kSmallRadius);
  omp_set_num_threads(1);
  ref.build(p, box, 0.0);
  ref.build_reverse();
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    PairList<D> list(kSkin, 2 * kRatio * kSmallRadius);
    list.build(p, box, 0.0);
    list.build_reverse();
    EXPECT_EQ(list.entries(), ref.entries()) << threads << " threads";
    EXPECT_EQ(list.start(), ref.start()) << threads << " threads";
    EXPECT_EQ(list.reverse_start(), ref.reverse_start()) << threads << " threads";
    EXPECT_EQ(list.reverse_pairs(), ref.reverse_pairs()) << threads << " threads";
  }
  omp_set_num_threads(saved);
  EXPECT_GT(ref.pair_count(), std::size_t(n));
}

TEST(PairListThreads, SameListForAnyThreadCount3D) { check_list_thread_independent<3>(2000, 0.64, 25); }
TEST(PairListThreads, SameListForAnyThreadCount2D) { check_list_thread_independent<2>(1000, 0.84, 26); }

// ---------------------------------------------------------------------------
// (c) The rebuild criterion 2 max|d_i| + |Gamma| (r_cut + s) <= s.
//
// Thresholds are probed at (1 -+ 1e-6) of the limit: the comparison is of
// squared lengths in double precision (relative error ~1e-16), so 1e-6 is
// far outside round-off yet pins the threshold to one part per million.
// Contacts: no tolerance (brute force, exact).

template <int D>
struct CriterionSetup {
  Box<D> box;
  Particles<D> p;  // state at the build (wrapped, sorted)
  PairList<D> list{kSkin, 2 * kRatio* kSmallRadius};
  double strain0 = 0.37;
};

template <int D>
CriterionSetup<D> criterion_setup(std::int64_t n, double phi, std::uint64_t seed) {
  CriterionSetup<D> s;
  s.box.offset = 0;
  s.p = dense_mixture<D>(n, phi, seed, s.box);
  s.box.offset = 0.37 * s.box.L;  // arbitrary sheared state; build strain != 0 on purpose
  s.list.rebuild(s.p, s.box, s.strain0);
  return s;
}

// State after strain gamma (affine map of the build state) plus nonaffine d.
template <int D>
void deformed(const CriterionSetup<D>& s, double gamma, const std::vector<Vec<D>>& d, Particles<D>& q, Box<D>& box) {
  q = s.p;
  box = s.box;
  box.offset += gamma * s.box.L;
  for (std::size_t i = 0; i < q.size(); ++i) {
    q.position[i][0] += gamma * s.p.position[i][1];
    if (!d.empty()) q.position[i] += d[i];
  }
}

template <int D>
Vec<D> random_unit(std::mt19937_64& g) {
  std::normal_distribution<double> nd;
  Vec<D> u;
  for (int a = 0; a < D; ++a) u[a] = nd(g);
  return u * (1.0 / std::sqrt(norm2(u)));
}

template <int D>
void check_criterion_thresholds(std::int64_t n, double phi, std::uint64_t seed) {
  CriterionSetup<D> s = criterion_setup<D>(n, phi, seed);
  const double skin = s.list.skin();
  const double rc_plus_s = s.list.list_cutoff();
  EXPECT_FALSE(s.list.needs_rebuild(s.p, s.strain0)) << "right after a build";

  std::mt19937_64 g(seed);
  Particles<D> q;
  Box<D> box;
  for (int t = 0; t < 20; ++t) {
    const std::size_t i = std::size_t(g() % s.p.size());
    const Vec<D> u = random_unit<D>(g);
    for (double f : {1.0 + 1e-6, 1.0 - 1e-6}) {
      std::vector<Vec<D>> d(s.p.size());
      d[i] = u * (f * 0.5 * skin);
      deformed(s, 0.0, d, q, box);
      EXPECT_EQ(s.list.needs_rebuild(q, s.strain0), f > 1) << "one particle moved by " << f << " skin/2";
    }
  }
  const double gmax = skin / rc_plus_s;
  for (double sign : {1.0, -1.0})
    for (double f : {1.0 + 1e-6, 1.0 - 1e-6}) {
      deformed(s, sign * f * gmax, {}, q, box);
      EXPECT_EQ(s.list.needs_rebuild(q, s.strain0 + sign * f * gmax), f > 1)
          << "affine strain alone " << sign * f << " skin/(r_cut + skin)";
    }
  // Both together: half the strain budget used, the rest by one particle.
  for (double f : {1.0 + 1e-6, 1.0 - 1e-6}) {
    const double gamma = -0.5 * gmax;
    const double budget = skin - std::abs(gamma) * rc_plus_s;
    std::vector<Vec<D>> d(s.p.size());
    d[3] = random_unit<D>(g) * (f * 0.5 * budget);
    deformed(s, gamma, d, q, box);
    EXPECT_EQ(s.list.needs_rebuild(q, s.strain0 + gamma), f > 1)
        << "strain gmax/2 with displacement " << f << " budget/2";
  }
}

TEST(PairListRebuildCriterion, Thresholds3D) { check_criterion_thresholds<3>(600, 0.64, 31); }
TEST(PairListRebuildCriterion, Thresholds2D) { check_criterion_thresholds<2>(400, 0.84, 32); }

// Randomised adversarial trials: a random strain Gamma, then displacements
// aimed so that the closest pairs *outside* the list move straight at each
// other (every other particle moves in a random direction), scaled by
// bisection to the largest size the engine's needs_rebuild() still accepts.
// At that size the list must still hold every contact. The accepted size
// must also be the criterion's budget/2 = (s - |Gamma| (r_cut + s))/2, to
// 1e-6 s (bisection to 2^-50 s; the rest is round-off), so an engine that is
// lax fails here and, if lax enough, by missed contacts. Control: the same
// attack at 1.5 budget/2 must produce missed contacts (and a rebuild
// request), which shows the trials are sharp enough to see a lax criterion.
template <int D>
std::vector<Vec<D>> attack_directions(const CriterionSetup<D>& s, const ListContents& listed, double gamma,
                                      std::mt19937_64& g) {
  const std::size_t N = s.p.size();
  // Unlisted pairs that displacements up to one skin each plus shear could bring into contact.
  auto cand = brute_force_pairs(s.p, s.box, 3 * s.list.skin() + std::abs(gamma) * 4.0);
  std::vector<BrutePair<D>> unlisted;
  for (const auto& c : cand)
    if (!listed.keys.count(pair_key<D>(c.i, c.j, c.n))) unlisted.push_back(c);
  std::sort(unlisted.begin(), unlisted.end(), [&](const auto& a, const auto& b) {
    return a.r - s.p.radius[a.i] - s.p.radius[a.j] < b.r - s.p.radius[b.i] - s.p.radius[b.j];
  });
  std::vector<Vec<D>> d(N);
  std::vector<bool> used(N, false);
  std::uniform_real_distribution<double> u01(0, 1);
  for (const auto& c : unlisted) {
    if (used[c.i] || used[c.j] || u01(g) < 0.2) continue;  // random skips vary the pairing between trials
    Vec<D> dir = s.p.position[c.i] - s.p.position[c.j] - s.box.shift(c.n);
    dir *= 1.0 / std::sqrt(norm2(dir));
    d[c.i] = -dir;
    d[c.j] = dir;
    used[c.i] = used[c.j] = true;
  }
  for (std::size_t i = 0; i < N; ++i)
    if (!used[i]) d[i] = random_unit<D>(g);
  return d;
}

template <int D>
std::vector<Vec<D>> scaled(const std::vector<Vec<D>>& d, double m) {
  std::vector<Vec<D>> out(d);
  for (auto& v : out) v *= m;
  return out;
}

template <int D>
void check_criterion_trials(std::int64_t n, double phi, std::uint64_t seed, int trials) {
  CriterionSetup<D> s = criterion_setup<D>(n, phi, seed);
  const ListContents listed = read_list(s.list, s.p.size());
  const double skin = s.list.skin(), rc_plus_s = s.list.list_cutoff();
  std::mt19937_64 g(seed * 7 + 1);
  std::uniform_real_distribution<double> ug(-1.0, 1.0);
  Particles<D> q;
  Box<D> box;
  std::size_t contacts = 0, missed = 0, lax_missed = 0;
  std::string first;
  for (int t = 0; t < trials; ++t) {
    const double gamma = ug(g) * (skin / rc_plus_s) * 0.999;
    const double budget = skin - std::abs(gamma) * rc_plus_s;
    const auto dirs = attack_directions(s, listed, gamma, g);
    auto accepted = [&](double m) {
      deformed(s, gamma, scaled(dirs, m), q, box);
      return !s.list.needs_rebuild(q, s.strain0 + gamma);
    };
    ASSERT_TRUE(accepted(0.0)) << "trial " << t << ": strain " << gamma << " alone is within the budget";
    ASSERT_FALSE(accepted(skin)) << "trial " << t << ": displacements of a whole skin accepted";
    double lo = 0, hi = skin;
    for (int it = 0; it < 50; ++it) (accepted(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    EXPECT_NEAR(lo, 0.5 * budget, 1e-6 * skin) << "trial " << t << ": accepted displacement vs budget/2";
    ASSERT_TRUE(accepted(lo));  // leaves q, box at the largest accepted state
    ASSERT_NO_FATAL_FAILURE(assert_near_primary_cell(q, box));
    const MissReport rep = missed_contacts(q, box, listed);
    contacts += rep.contacts;
    if (rep.missed && first.empty()) first = "trial " + std::to_string(t) + ": " + rep.first_miss;
    missed += rep.missed;
  }
  for (int t = 0; t < trials / 5; ++t) {  // control: displacements 1.5x the allowed size
    const double gamma = ug(g) * (skin / rc_plus_s) * 0.5;
    const double m = 1.5 * 0.5 * (skin - std::abs(gamma) * rc_plus_s);
    deformed(s, gamma, scaled(attack_directions(s, listed, gamma, g), m), q, box);
    EXPECT_TRUE(s.list.needs_rebuild(q, s.strain0 + gamma));
    lax_missed += missed_contacts(q, box, listed).missed;
  }
  std::cout << "[          ] D=" << D << ": " << trials << " trials, " << contacts << " contacts, " << missed
            << " missed; control (1.5x too far) missed " << lax_missed << "\n";
  EXPECT_EQ(missed, 0u) << first;
  EXPECT_GT(lax_missed, 0u) << "the attack is too weak to detect a lax criterion";
}

TEST(PairListRebuildCriterion, RandomisedTrialsMissNothing3D) { check_criterion_trials<3>(600, 0.64, 41, 60); }
TEST(PairListRebuildCriterion, RandomisedTrialsMissNothing2D) { check_criterion_trials<2>(400, 0.84, 42, 100); }

// ---------------------------------------------------------------------------
// A particle whose wrapped fractional coordinate lands within round-off of a
// cell face (just below 0). Tolerance: none, contacts are exact.
//
// Particle A is put within a few ulps of a lattice face (x face, and in half
// the trials also the y face) of a sheared box, with neighbours at +-0.7
// along x and y (R = 0.5: all in contact with A). After rebuild() the list
// must hold A's contacts. Box::wrap can return a fractional coordinate of
// about -1e-17 there, and assign_cells maps that by modular arithmetic into
// the LAST cell, so the stencil sees A one whole box length away (or, since
// build() checks its input range, rebuild() throws). Either fails the trial.
template <int D>
void check_face_particles(std::uint64_t seed, int trials) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  int failing_trials = 0, outside = 0, threw = 0;
  std::string first;
  for (int t = 0; t < trials; ++t) {
    Box<D> box{6.5 + 10 * u01(g), 0};
    box.offset = (u01(g) - 0.5) * box.L;
    Image<D> nimg;
    for (int a = 0; a < D; ++a) nimg[a] = int(g() % 5) - 2;
    Vec<D> s;  // fractional coordinates of A: x on a face, y on a face or random
    s[0] = 0;
    s[1] = (t % 2) ? 0.0 : 0.1 + 0.8 * u01(g);
    if constexpr (D == 3) s[2] = 0.1 + 0.8 * u01(g);
    Vec<D> ra = box.shift(nimg);
    for (int m = 0; m < D; ++m) ra += box.lattice_vector(m) * s[m];
    for (int a = 0; a < D; ++a) {  // a few ulps either way
      const int k = int(g() % 7) - 3;
      for (int q = 0; q < std::abs(k); ++q) ra[a] = std::nextafter(ra[a], k > 0 ? 1e300 : -1e300);
    }
    Particles<D> p;
    p.resize(5);
    for (int k = 0; k < 5; ++k) {
      p.tag[k] = k;
      p.radius[k] = 0.5;
      p.species[k] = 0;
      p.position[k] = ra;
    }
    p.position[1][0] += 0.7;
    p.position[2][0] -= 0.7;
    p.position[3][1] += 0.7;
    p.position[4][1] -= 0.7;
    PairList<D> list(kSkin, 1.0);
    try {
      list.rebuild(p, box, 0.0);
    } catch (const std::exception& e) {  // a run-stopping failure: count it like a miss
      ++failing_trials;
      ++threw;
      if (first.empty()) first = "trial " + std::to_string(t) + ": rebuild() threw: " + e.what();
      continue;
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec<D> f = box.fractional(p.position[i]);
      for (int a = 0; a < D; ++a) outside += !(f[a] >= 0 && f[a] < 1);
    }
    const MissReport rep = missed_contacts(p, box, read_list(list, p.size()));
    EXPECT_GE(rep.contacts, 4u);
    if (rep.missed) {
      ++failing_trials;
      if (first.empty()) {
        std::ostringstream o;
        o.precision(17);
        o << "trial " << t << " (L = " << box.L << ", offset = " << box.offset << "): " << rep.missed << " of "
          << rep.contacts << " contacts missed, e.g. " << rep.first_miss;
        first = o.str();
      }
    }
  }
  std::cout << "[          ] D=" << D << ": " << outside << " wrapped coordinates outside [0,1), " << failing_trials
            << " of " << trials << " trials failed (" << threw << " of them: rebuild() threw)\n";
  EXPECT_EQ(failing_trials, 0) << first;
}

TEST(PairListFaceParticles, ContactsOfParticleOnCellFace2D) { check_face_particles<2>(51, 4000); }
TEST(PairListFaceParticles, ContactsOfParticleOnCellFace3D) { check_face_particles<3>(52, 4000); }

// ---------------------------------------------------------------------------
// (d) Box helpers.

template <int D>
Vec<D> random_vec(std::mt19937_64& g, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vec<D> v;
  for (int a = 0; a < D; ++a) v[a] = u(g);
  return v;
}

// minimum_image vs brute-force nearest image. Input: a separation d with
// |d| < L/2, plus a random lattice vector shift(m) with m in [-2, 2]^d (or
// none); brute force over k in [-4, 4]^d. |d| < L/2 makes the nearest image
// unique (every nonzero lattice vector is at least L long), so the image
// must match exactly. Vector tolerance 1e-12 L: the two sides subtract the
// same lattice vector in different orders, ~10 ulp of |m| L.
template <int D>
void check_minimum_image(std::uint64_t seed, double max_offset_fraction) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int t = 0; t < 4000; ++t) {
    Box<D> box{3.0 + 30 * u01(g), 0};
    box.offset = (2 * u01(g) - 1) * max_offset_fraction * box.L;
    if (t % 50 == 0) box.offset = -0.5 * box.L;
    Vec<D> d;
    do d = random_vec<D>(g, -0.5 * box.L, 0.5 * box.L);
    while (norm2(d) >= 0.25 * box.L * box.L);
    Image<D> m{};
    if (t % 2)
      for (int a = 0; a < D; ++a) m[a] = int(g() % 5) - 2;
    const Vec<D> dr = d + box.shift(m);

    Image<D> best{};
    double best2 = 1e300;
    constexpr int kz = D == 3 ? 4 : 0;
    for (int kx = -4; kx <= 4; ++kx)
      for (int ky = -4; ky <= 4; ++ky)
        for (int kzz = -kz; kzz <= kz; ++kzz) {
          Image<D> k{};
          k[0] = kx;
          k[1] = ky;
          if constexpr (D == 3) k[2] = kzz;
          const double r2 = norm2(dr - box.shift(k));
          if (r2 < best2) {
            best2 = r2;
            best = k;
          }
        }

    Image<D> n;
    const Vec<D> out = box.minimum_image(dr, &n);
    ASSERT_EQ(n, best) << "trial " << t << ": offset/L = " << box.offset / box.L;
    ASSERT_EQ(n, m);
    const Vec<D> ref = dr - box.shift(best);
    for (int a = 0; a < D; ++a) {
      ASSERT_NEAR(out[a], ref[a], 1e-12 * box.L) << "trial " << t;
      ASSERT_NEAR(out[a], d[a], 1e-12 * box.L) << "trial " << t;
    }
    // Without the image argument, the same vector.
    ASSERT_EQ(box.minimum_image(dr), out);
  }
}

TEST(PairListBox, MinimumImageIsNearestImage2D) { check_minimum_image<2>(61, 0.5); }
TEST(PairListBox, MinimumImageIsNearestImage3D) { check_minimum_image<3>(62, 0.5); }
// Between builds the offset is continuous and may exceed L/2 (up to
// 0.5 + skin/(r_cut + skin) ~ 0.63 L): same requirement.
TEST(PairListBox, MinimumImageUnfoldedOffset3D) { check_minimum_image<3>(63, 0.7); }

// wrap(): fractional coordinates in [0, 1), and wrap(r) - r a lattice
// vector. Lattice-vector check: fractional difference within 1e-9 of an
// integer (|r| up to 6 L: round-off ~1e-15 relative) and the vector itself
// within 1e-12 (6 L) of shift(n).
template <int D>
void check_wrap_generic(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int t = 0; t < 20000; ++t) {
    Box<D> box{3.0 + 30 * u01(g), 0};
    box.offset = (2 * u01(g) - 1) * 0.65 * box.L;
    const Vec<D> r = random_vec<D>(g, -5 * box.L, 5 * box.L);
    const Vec<D> w = box.wrap(r);
    const Vec<D> f = box.fractional(w);
    const Vec<D> df = box.fractional(r) - f;
    Image<D> n;
    for (int a = 0; a < D; ++a) {
      ASSERT_GE(f[a], 0.0) << "trial " << t;
      ASSERT_LT(f[a], 1.0) << "trial " << t;
      n[a] = int(std::nearbyint(df[a]));
      ASSERT_NEAR(df[a], n[a], 1e-9);
    }
    const Vec<D> back = w + box.shift(n);
    for (int a = 0; a < D; ++a) ASSERT_NEAR(back[a], r[a], 1e-12 * 6 * box.L);
    const Vec<D> ww = box.wrap(w);
    for (int a = 0; a < D; ++a) ASSERT_NEAR(ww[a], w[a], 1e-12 * box.L) << "wrap is not idempotent";
  }
}

TEST(PairListBox, WrapMapsIntoUnitCell2D) { check_wrap_generic<2>(71); }
TEST(PairListBox, WrapMapsIntoUnitCell3D) { check_wrap_generic<3>(72); }

// The same range requirement at positions within a few ulps of a lattice
// face (lattice points and face planes): exactly where round-off decides.
// No tolerance: the documented contract is fractional in [0, 1).
template <int D>
void check_wrap_faces(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  int bad[3] = {0, 0, 0};
  std::string first;
  const int trials = 200000;
  for (int t = 0; t < trials; ++t) {
    Box<D> box{3.0 + 30 * u01(g), 0};
    box.offset = (2 * u01(g) - 1) * 0.5 * box.L;
    if (t % 4 == 0) box.offset = 0;
    Image<D> m;
    for (int a = 0; a < D; ++a) m[a] = int(g() % 7) - 3;
    Vec<D> r = box.shift(m);
    if (t % 3 == 1) r += box.lattice_vector(1) * u01(g);  // on an x face, random y
    for (int a = 0; a < D; ++a) {
      const int k = int(g() % 5) - 2;
      for (int q = 0; q < std::abs(k); ++q) r[a] = std::nextafter(r[a], k > 0 ? 1e300 : -1e300);
    }
    const Vec<D> f = box.fractional(box.wrap(r));
    for (int a = 0; a < D; ++a)
      if (!(f[a] >= 0.0 && f[a] < 1.0)) {
        ++bad[a];
        if (first.empty()) {
          std::ostringstream o;
          o.precision(17);
          o << "L = " << box.L << ", offset = " << box.offset << ", r = (" << r[0] << ", " << r[1]
            << (D == 3 ? ", " + std::to_string(r[D - 1]) : std::string()) << ") -> fractional[" << a << "] = " << f[a];
          first = o.str();
        }
      }
  }
  std::cout << "[          ] D=" << D << ": out of [0,1) after wrap: x " << bad[0] << ", y " << bad[1]
            << (D == 3 ? ", z " + std::to_string(bad[2]) : std::string()) << " of " << trials << "\n";
  EXPECT_EQ(bad[0] + bad[1] + bad[2], 0) << "e.g. " << first;
}

TEST(PairListBox, WrapNearFacesStaysInUnitCell2D) { check_wrap_faces<2>(73); }
TEST(PairListBox, WrapNearFacesStaysInUnitCell3D) { check_wrap_faces<3>(74); }

// Lattice algebra. Tolerance 1e-12 (relative to L or 2 pi): a handful of
// roundings on numbers of order L.
template <int D>
void check_lattice(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int t = 0; t < 2000; ++t) {
    Box<D> box{2.0 + 30 * u01(g), 0};
    box.offset = (2 * u01(g) - 1) * 0.65 * box.L;
    const double L = box.L, tol = 1e-12 * L;
    // wrapped_offset: in [-L/2, L/2) and differs by a multiple of L.
    const double w = box.wrapped_offset();
    ASSERT_GE(w, -0.5 * L);
    ASSERT_LT(w, 0.5 * L);
    ASSERT_NEAR(std::remainder(box.offset - w, L), 0.0, tol);
    // shift(unit m) == lattice_vector(m); shift(n) == sum n_m a_m; fractional(shift(n)) == n.
    for (int m = 0; m < D; ++m) {
      Image<D> e{};
      e[m] = 1;
      ASSERT_EQ(box.shift(e), box.lattice_vector(m));
    }
    Image<D> n;
    for (int a = 0; a < D; ++a) n[a] = int(g() % 9) - 4;
    Vec<D> sum{};
    for (int m = 0; m < D; ++m) sum += box.lattice_vector(m) * double(n[m]);
    const Vec<D> sh = box.shift(n), fs = box.fractional(sh);
    for (int a = 0; a < D; ++a) {
      ASSERT_NEAR(sh[a], sum[a], 10 * tol);
      ASSERT_NEAR(fs[a], n[a], 1e-11);
    }
    // r = sum_m s_m a_m inverts fractional().
    const Vec<D> s = random_vec<D>(g, -2, 3);
    Vec<D> r{};
    for (int m = 0; m < D; ++m) r += box.lattice_vector(m) * s[m];
    const Vec<D> sb = box.fractional(r);
    for (int a = 0; a < D; ++a) ASSERT_NEAR(sb[a], s[a], 1e-12 * 4);
    // Face distance along m: the component of a_m normal to the other
    // lattice vectors' plane (area / base length in 2D, volume / base area
    // in 3D, which for this lattice is L^2 / |a_2| along x and L along y, z).
    ASSERT_NEAR(box.face_distance(0), L * L / std::sqrt(norm2(box.lattice_vector(1))), tol);
    for (int m = 1; m < D; ++m) ASSERT_NEAR(box.face_distance(m), L, tol);
    // edges(): rows are the lattice vectors.
    const auto e = box.edges();
    for (int m = 0; m < D; ++m)
      for (int a = 0; a < D; ++a) ASSERT_EQ(e[m * D + a], box.lattice_vector(m)[a]);
    // image velocity: n_y gammadot L e_x.
    const Vec<D> v = box.image_velocity(n, 0.3);
    ASSERT_NEAR(v[0], n[1] * 0.3 * L, tol);
    for (int a = 1; a < D; ++a) ASSERT_EQ(v[a], 0.0);
  }
  // Image codes and packed entries round-trip for every stencil image.
  std::unordered_set<int> codes;
  for (const Image<D>& n : unit_images<D>()) {
    const int code = image_code<D>(n);
    ASSERT_TRUE(codes.insert(code).second) << "two images share code " << code;
    ASSERT_GE(code, 0);
    ASSERT_LT(code, kImageCodes<D>);
    ASSERT_EQ(image_of_code<D>(code), n);
    for (std::uint32_t j : {0u, 1u, 12345u, PairEntry::kIndexMask}) {
      const std::uint32_t e = PairEntry::pack(j, code);
      ASSERT_EQ(PairEntry::index(e), j);
      ASSERT_EQ(PairEntry::code(e), code);
    }
  }
}

TEST(PairListBox, LatticeAlgebra2D) { check_lattice<2>(81); }
TEST(PairListBox, LatticeAlgebra3D) { check_lattice<3>(82); }

// reciprocal_vector(m) . lattice_vector(n) = 2 pi delta_mn, and |b_m| =
// 2 pi / face_distance(m). Tolerance 1e-12 relative to 2 pi (a few
// roundings). Offsets in [-L/2, L/2) and the unfolded range up to 0.65 L;
// offset 0 (where any diagonal guess passes) is only one of the cases.
template <int D>
void check_reciprocal(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int t = 0; t < 200; ++t) {
    Box<D> box{2.0 + 30 * u01(g), 0};
    box.offset = t == 0 ? 0.0 : (2 * u01(g) - 1) * 0.65 * box.L;
    for (int m = 0; m < D; ++m) {
      for (int k = 0; k < D; ++k)
        ASSERT_NEAR(dot(box.reciprocal_vector(m), box.lattice_vector(k)), m == k ? 2 * M_PI : 0.0, 1e-12 * 2 * M_PI)
            << "b_" << m << " . a_" << k << " with L = " << box.L << ", offset/L = " << box.offset / box.L;
      ASSERT_NEAR(std::sqrt(norm2(box.reciprocal_vector(m))), 2 * M_PI / box.face_distance(m), 1e-12 * 2 * M_PI / box.L)
          << "|b_" << m << "| with offset/L = " << box.offset / box.L;
    }
  }
}

TEST(PairListBox, ReciprocalVectors2D) { check_reciprocal<2>(83); }
TEST(PairListBox, ReciprocalVectors3D) { check_reciprocal<3>(84); }

}  // namespace
}  // namespace granflow
