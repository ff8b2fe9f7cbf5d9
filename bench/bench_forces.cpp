// Micro-benchmarks of the engine's hot parts on a relaxed, sheared 3D state:
// one force evaluation, one pair-list build, one MD step.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "dynamics/md_system.hpp"
#include "packing.hpp"

using namespace granflow;

namespace {

dynamics::MdSystem<3> sheared_state(std::int64_t n) {
  Box<3> box{box_length_for<3>(n, 1.4, 0.66), 0};
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50;
  dynamics::MdSystem<3> s(random_mixture<3>(n, 1.4, box, 7), box, par);
  s.start();
  for (int k = 0; k < 2000; ++k) s.advance(false);
  s.set_gammadot(2.5e-5 / par.law.time_unit());
  s.start();
  for (int k = 0; k < 500; ++k) s.advance(false);
  return s;
}

void BM_Forces(benchmark::State& state) {
  auto s = sheared_state(state.range(0));
  auto p = s.particles();
  auto box = s.box();
  auto list = s.pair_list();
  for (auto _ : state) compute_forces(p, box, list, s.parameters().law, s.parameters().gammadot);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] = double(list.pair_count()) / double(state.range(0));
}

// The minimisers' evaluation: harmonic forces of the positions alone.
void BM_HarmonicForces(benchmark::State& state) {
  auto s = sheared_state(state.range(0));
  auto p = s.particles();
  auto box = s.box();
  auto list = s.pair_list();
  const Harmonic law{s.parameters().law.stiffness};
  for (auto _ : state) compute_forces(p, box, list, law, 0.0);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] = double(list.pair_count()) / double(state.range(0));
}

// The same two evaluations with the Hertzian law (contact.law = "hertz"):
// the linear law's k and eta times sqrt(zeta R_eff), on the same state.
void BM_HertzForces(benchmark::State& state) {
  auto s = sheared_state(state.range(0));
  auto p = s.particles();
  auto box = s.box();
  auto list = s.pair_list();
  const HertzSpringDashpot law{s.parameters().law.stiffness, s.parameters().law.damping};
  for (auto _ : state) compute_forces(p, box, list, law, s.parameters().gammadot);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] = double(list.pair_count()) / double(state.range(0));
}

void BM_HertzEnergyForces(benchmark::State& state) {
  auto s = sheared_state(state.range(0));
  auto p = s.particles();
  auto box = s.box();
  auto list = s.pair_list();
  const Hertz law{s.parameters().law.stiffness};
  for (auto _ : state) compute_forces(p, box, list, law, 0.0);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] = double(list.pair_count()) / double(state.range(0));
}

void BM_PairListBuild(benchmark::State& state) {
  auto s = sheared_state(state.range(0));
  auto p = s.particles();
  auto box = s.box();
  PairList<3> list(0.2, 1.4);
  for (auto _ : state) list.build(p, box, 0.0);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_Step(benchmark::State& state) {
  auto s = sheared_state(state.range(0));
  for (auto _ : state) s.advance(false);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK(BM_Forces)->Arg(4096)->Arg(8192)->Arg(65536)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HarmonicForces)->Arg(4096)->Arg(65536)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HertzForces)->Arg(4096)->Arg(8192)->Arg(65536)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HertzEnergyForces)->Arg(4096)->Arg(65536)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PairListBuild)->Arg(8192)->Arg(65536)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step)->Arg(8192)->Arg(65536)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
