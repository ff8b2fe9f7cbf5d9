// Determinism of the MD engine (dynamics/md_system.hpp): the trajectory does
// not depend on the OpenMP thread count, a checkpoint resumes bit for bit
// (in memory and through the HDF5 checkpoint file), and asking for contact
// sums does not perturb the trajectory.
//
// The runs are dense (phi = 0.66, 3D), start from random overlapping
// positions and are sheared, so the dynamics is chaotic: a one-ulp change
// anywhere grows past any useful tolerance within the run (the
// ChaosAmplifiesOneUlp control below shows it). Agreement to 1e-9 across
// thread counts therefore means the same arithmetic in the same order, not
// "close enough".
#include <gtest/gtest.h>
#include <omp.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <tuple>
#include <sstream>
#include <string>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "dynamics/md_state.hpp"
#include "io/checkpoint.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "team.hpp"
#include "tests/support/temp_dir.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

constexpr double kRatio = 1.4;

// gammadot t0 = 1e-3 (t0 = eta / k_s), dt = t_c / 50: the project's defaults.
dynamics::MdParameters sheared_parameters(double gammadot_t0 = 1e-3, ShearScheme scheme = ShearScheme::sllod) {
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50.0;
  par.gammadot = gammadot_t0 / par.law.time_unit();
  par.scheme = scheme;
  par.skin = 0.2;
  return par;
}

dynamics::MdSystem<3> dense_system(std::int64_t n, double phi, std::uint64_t seed, const dynamics::MdParameters& par) {
  Box<3> box{box_length_for<3>(n, kRatio, phi), 0.0};
  dynamics::MdSystem<3> sys(random_mixture<3>(n, kRatio, box, seed), box, par);
  sys.start();
  return sys;
}

struct RunResult {
  io::Frame frame;            // positions / velocities in tag order
  std::vector<double> force;  // in tag order
  std::int64_t builds = 0;
  double offset = 0;
  double box_length = 0;
};

RunResult run_with_threads(int threads, std::int64_t n, double phi, std::uint64_t seed, int steps,
                           const dynamics::MdParameters& par, double perturb_ulps_of_first = 0) {
  ThreadCount tc(threads);
  Box<3> box{box_length_for<3>(n, kRatio, phi), 0.0};
  Particles<3> p = random_mixture<3>(n, kRatio, box, seed);
  if (perturb_ulps_of_first > 0) p.position[0][0] = std::nextafter(p.position[0][0], 1e300);
  dynamics::MdSystem<3> sys(std::move(p), box, par);
  sys.start();
  for (int s = 0; s < steps; ++s) sys.advance(false);
  RunResult r;
  r.frame = dynamics::md_frame(sys);
  const auto& q = sys.particles();
  r.frame.position = io::all_rows(r.frame.position_rows, std::int64_t(q.size()), 3);
  r.frame.velocity = io::all_rows(r.frame.velocity_rows, std::int64_t(q.size()), 3);
  r.force.assign(q.size() * 3, 0.0);
  for (std::size_t i = 0; i < q.size(); ++i)
    for (int a = 0; a < 3; ++a) r.force[q.tag[i] * 3 + a] = q.force[i][a];
  r.builds = sys.pair_list().builds();
  r.offset = sys.box().offset;
  r.box_length = sys.box().L;
  return r;
}

struct Difference {
  double max_abs = 0;
  std::size_t not_identical = 0;
};

// Position differences through the minimum image (a coordinate that wraps
// differently would otherwise show as a jump of L), velocities plainly.
Difference position_difference(const RunResult& a, const RunResult& b) {
  Difference d;
  const Box<3> box{a.box_length, a.frame.lees_edwards_offset};
  for (std::size_t i = 0; i < a.frame.position.size() / 3; ++i) {
    Vec<3> dr;
    for (int k = 0; k < 3; ++k) {
      dr[k] = a.frame.position[3 * i + k] - b.frame.position[3 * i + k];
      d.not_identical += a.frame.position[3 * i + k] != b.frame.position[3 * i + k];
    }
    dr = box.minimum_image(dr);
    for (int k = 0; k < 3; ++k) d.max_abs = std::max(d.max_abs, std::abs(dr[k]));
  }
  return d;
}

Difference plain_difference(const std::vector<double>& a, const std::vector<double>& b) {
  Difference d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d.max_abs = std::max(d.max_abs, std::abs(a[i] - b[i]));
    d.not_identical += a[i] != b[i];
  }
  return d;
}

// ---------------------------------------------------------------------------
// (a) The same trajectory for any thread count.
//
// N = 2000 (3D), phi = 0.66, gammadot t0 = 1e-3, 2500 steps from a random
// start. Tolerance 1e-9 on every coordinate and velocity component: the
// engine claims a fixed force-summation order for any thread count, so the
// runs should agree bit for bit; 1e-9 is the requested bound, and the chaos
// control shows that any arithmetic difference (even one ulp in one
// coordinate) ends far above it. Pair-list build counts must be equal.

constexpr std::int64_t kThreadsN = 2000;
constexpr double kPhi = 0.66;
constexpr int kThreadsSteps = 2500;

TEST(DeterminismThreads, SameTrajectoryFor1And2And3Threads) {
  const dynamics::MdParameters par = sheared_parameters();
  const RunResult one = run_with_threads(1, kThreadsN, kPhi, 101, kThreadsSteps, par);
  EXPECT_GT(one.builds, 20) << "the run must rebuild the list many times";
  // The offset must have been folded at a rebuild at least once (strain
  // ~0.7 > 0.5): the continuous offset then differs from strain L by L.
  EXPECT_GT(std::abs(one.offset - one.frame.strain * one.box_length), 0.5 * one.box_length)
      << "no offset flip in the run";
  for (int threads : {2, 3}) {
    const RunResult other = run_with_threads(threads, kThreadsN, kPhi, 101, kThreadsSteps, par);
    const Difference dx = position_difference(one, other);
    const Difference dv = plain_difference(one.frame.velocity, other.frame.velocity);
    const Difference df = plain_difference(one.force, other.force);
    std::cout << "[          ] " << threads << " threads vs 1: max |dx| = " << dx.max_abs << " (" << dx.not_identical
              << " coordinates not bit-identical), max |dv| = " << dv.max_abs << ", max |dF| = " << df.max_abs
              << ", builds " << other.builds << " vs " << one.builds << "\n";
    EXPECT_LE(dx.max_abs, 1e-9) << threads << " threads";
    EXPECT_LE(dv.max_abs, 1e-9) << threads << " threads";
    EXPECT_EQ(other.builds, one.builds) << threads << " threads";
    EXPECT_EQ(other.frame.step, one.frame.step);
    EXPECT_EQ(other.frame.strain, one.frame.strain);
  }
}

// Control for the tolerance above: the same run with one coordinate of one
// particle moved by one ulp ends more than 1e-9 away (same 2500 steps). If
// this failed, the dynamics would be too tame for the 1e-9 thread-count
// tolerance to mean "identical arithmetic".
TEST(DeterminismThreads, ChaosAmplifiesOneUlp) {
  const dynamics::MdParameters par = sheared_parameters();
  const RunResult ref = run_with_threads(2, kThreadsN, kPhi, 101, kThreadsSteps, par);
  const RunResult bumped = run_with_threads(2, kThreadsN, kPhi, 101, kThreadsSteps, par, 1);
  const Difference dx = position_difference(ref, bumped);
  std::cout << "[          ] one ulp in x_0 at the start -> max |dx| = " << dx.max_abs << " after " << kThreadsSteps
            << " steps\n";
  // Measured: ~1.7e-8 (a factor ~1e7 over the run), i.e. above the 1e-9
  // tolerance of the thread-count test; a summation-order change perturbs
  // every particle every step, so it would end at least this far off.
  EXPECT_GT(dx.max_abs, 1e-9);
}

// ---------------------------------------------------------------------------
// (b) Checkpoint / resume identity. No tolerance: positions, velocities and
// forces of the resumed run must equal the uninterrupted run's exactly
// (compared with ==, and also bitwise so that -0.0 vs 0.0 would count), in
// the engine's internal order, with the same tags in the same slots.

constexpr std::int64_t kResumeN = 1000;
constexpr int kResumeSteps = 1600;

struct Mismatch {
  std::size_t count = 0;
  std::string first;
};

Mismatch compare_exact(const char* what, const std::vector<Vec<3>>& a, const std::vector<Vec<3>>& b) {
  Mismatch m;
  if (a.size() != b.size()) return {a.size() + b.size() + 1, std::string(what) + ": sizes differ"};
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!(a[i][k] == b[i][k]) || std::bit_cast<std::uint64_t>(a[i][k]) != std::bit_cast<std::uint64_t>(b[i][k])) {
        if (m.count++ == 0) {
          std::ostringstream s;
          s.precision(17);
          s << what << "[" << i << "][" << k << "]: " << a[i][k] << " vs " << b[i][k];
          m.first = s.str();
        }
      }
  return m;
}

void expect_same_state(const dynamics::MdSystem<3>& a, const dynamics::MdSystem<3>& b, const std::string& label) {
  SCOPED_TRACE(label);
  EXPECT_EQ(a.step(), b.step());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.strain(), b.strain());
  EXPECT_EQ(a.box().offset, b.box().offset);
  EXPECT_EQ(a.particles().tag, b.particles().tag);
  for (const auto& [name, m] :
       {std::pair{"position", compare_exact("position", a.particles().position, b.particles().position)},
        std::pair{"velocity", compare_exact("velocity", a.particles().velocity, b.particles().velocity)},
        std::pair{"force", compare_exact("force", a.particles().force, b.particles().force)}})
    EXPECT_EQ(m.count, 0u) << name << " differs, first: " << m.first;
}

class DeterminismCheckpoint : public test_support::TempDirTest {};

TEST_F(DeterminismCheckpoint, ResumeIsBitIdentical) {
  const dynamics::MdParameters par = sheared_parameters();
  // Pass 1: where does the run rebuild?
  std::vector<int> rebuilt_at(kResumeSteps + 1, 0);
  {
    dynamics::MdSystem<3> probe = dense_system(kResumeN, kPhi, 202, par);
    while (probe.step() < kResumeSteps) {
      const std::int64_t before = probe.pair_list().builds();
      probe.advance(false);
      rebuilt_at[probe.step()] = probe.pair_list().builds() != before;
    }
  }
  // Checkpoint A at a step that did not rebuild, with builds before it: the
  // middle of the longest build interval within steps 500..1200, so that the
  // restored build state (positions, offset, strain at the build) decides
  // the next rebuild. Checkpoint B right after the first rebuild after 900.
  std::int64_t k_quiet = -1, k_fresh = -1, best = 0;
  for (std::int64_t s0 = 500, last = -1; s0 <= 1200; ++s0) {
    if (!rebuilt_at[s0]) continue;
    if (last >= 0 && s0 - last > best) {
      best = s0 - last;
      k_quiet = (s0 + last) / 2;
    }
    last = s0;
  }
  for (std::int64_t s0 = 900; s0 <= kResumeSteps && k_fresh < 0; ++s0)
    if (rebuilt_at[s0]) k_fresh = s0;
  ASSERT_GT(best, 6) << "no build interval long enough to checkpoint inside";
  ASSERT_GT(k_fresh, 0);

  // Pass 2, the reference: same run (so it must rebuild at the same steps), taking the checkpoints.
  dynamics::MdSystem<3> ref = dense_system(kResumeN, kPhi, 202, par);
  std::optional<io::Checkpoint> quiet, fresh;
  std::int64_t builds_at_quiet = 0, builds_at_fresh = 0;
  const std::int64_t builds0 = ref.pair_list().builds();
  int rerun_differs = 0;
  while (ref.step() < kResumeSteps) {
    const std::int64_t before = ref.pair_list().builds();
    ref.advance(false);
    rerun_differs += int(ref.pair_list().builds() != before) != rebuilt_at[ref.step()];
    if (ref.step() == k_quiet) {
      quiet = dynamics::md_checkpoint(ref);
      builds_at_quiet = ref.pair_list().builds();
    }
    if (ref.step() == k_fresh) {
      fresh = dynamics::md_checkpoint(ref);
      builds_at_fresh = ref.pair_list().builds();
    }
  }
  EXPECT_EQ(rerun_differs, 0) << "the same run rebuilt at different steps the second time";
  ASSERT_TRUE(quiet.has_value());
  ASSERT_TRUE(fresh.has_value());
  const std::int64_t builds_end = ref.pair_list().builds();
  std::cout << "[          ] checkpoints at steps " << quiet->step << " (middle of a " << best
            << "-step build interval) and " << fresh->step << " (just rebuilt); builds " << builds_at_quiet - builds0
            << ", " << builds_at_fresh - builds0 << ", " << builds_end - builds0 << " (end)\n";
  // The resumed runs must themselves rebuild, or the restored list state is untested.
  EXPECT_GT(builds_end - builds_at_quiet, 3);
  EXPECT_GT(builds_end - builds_at_fresh, 3);
  // Checkpoint B really is at a build: the build positions are the positions.
  EXPECT_EQ(fresh->build_position, fresh->position);
  EXPECT_NE(quiet->build_position, quiet->position);

  auto resume = [&](const io::Checkpoint& c, std::int64_t builds_at, const std::string& label) {
    dynamics::MdSystem<3> r = dynamics::md_from_checkpoint<3>(c, par);
    // The restored build state is the checkpoint's.
    EXPECT_EQ(r.pair_list().build_strain(), c.build_strain) << label;
    EXPECT_EQ(r.pair_list().build_offset(), c.build_offset) << label;
    EXPECT_EQ(run::flatten(r.pair_list().build_position()), c.build_position) << label;
    const std::int64_t restored_builds = r.pair_list().builds();
    while (r.step() < kResumeSteps) r.advance(false);
    expect_same_state(ref, r, label);
    EXPECT_EQ(r.pair_list().builds() - restored_builds, builds_end - builds_at)
        << label << ": rebuild decisions differ";
  };
  resume(*quiet, builds_at_quiet, "in memory, checkpoint without rebuild");
  resume(*fresh, builds_at_fresh, "in memory, checkpoint right after a rebuild");

  // Through the HDF5 checkpoint file.
  for (const auto& [c, builds_at, name] :
       {std::tuple{&*quiet, builds_at_quiet, "quiet.h5"}, std::tuple{&*fresh, builds_at_fresh, "fresh.h5"}}) {
    const fs::path path = dir_ / name;
    io::write_checkpoint(path, *c);
    const io::Checkpoint back = io::read_checkpoint(path);
    EXPECT_EQ(back.position, c->position);
    EXPECT_EQ(back.build_position, c->build_position);
    EXPECT_EQ(back.continuous_offset, c->continuous_offset);
    resume(back, builds_at, std::string("through file ") + name);
  }
}

// Resuming with a different thread count than the one that wrote the
// checkpoint: still bit-identical (the thread-count independence of (a)
// applied across a restart).
TEST_F(DeterminismCheckpoint, ResumeWithOtherThreadCount) {
  const dynamics::MdParameters par = sheared_parameters();
  std::optional<io::Checkpoint> c;
  dynamics::MdSystem<3> ref = [&] {
    ThreadCount tc(2);
    dynamics::MdSystem<3> s = dense_system(kResumeN, kPhi, 203, par);
    while (s.step() < kResumeSteps) {
      s.advance(false);
      if (s.step() == 700) c = dynamics::md_checkpoint(s);
    }
    return s;
  }();
  ThreadCount tc(1);
  dynamics::MdSystem<3> r = dynamics::md_from_checkpoint<3>(*c, par);
  while (r.step() < kResumeSteps) r.advance(false);
  expect_same_state(ref, r, "written with 2 threads, resumed with 1");
}

// ---------------------------------------------------------------------------
// (c) Sampling does not change the trajectory: advance(true) at every step
// against advance(false). No tolerance (exact, bitwise), compared every 100
// steps and at the end; forces and velocities too.

TEST(DeterminismSampling, SumsDoNotPerturbTrajectory) {
  const dynamics::MdParameters par = sheared_parameters(1e-2);
  dynamics::MdSystem<3> a = dense_system(kResumeN, kPhi, 303, par);
  dynamics::MdSystem<3> b = dense_system(kResumeN, kPhi, 303, par);
  std::int64_t contacts = 0;
  for (int s = 1; s <= 1200; ++s) {
    const auto sums = a.advance(true);
    ASSERT_TRUE(sums.has_value());
    contacts += sums->contacts;
    EXPECT_FALSE(b.advance(false).has_value());
    if (s % 100 == 0) {
      const Mismatch m = compare_exact("position", a.particles().position, b.particles().position);
      ASSERT_EQ(m.count, 0u) << "step " << s << ": " << m.first;
    }
  }
  EXPECT_GT(contacts, 0) << "the sums must have been computed on a state with contacts";
  EXPECT_GT(a.pair_list().builds(), 10);
  expect_same_state(a, b, "advance(true) vs advance(false)");
  // observe() between steps is also side-effect free.
  (void)a.observe();
  a.advance(false);
  b.advance(false);
  expect_same_state(a, b, "after observe()");
}

}  // namespace
}  // namespace granflow
