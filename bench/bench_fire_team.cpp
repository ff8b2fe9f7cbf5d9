// Where the time of an AQS minimisation goes on one thread and on a team of
// two (issue: two threads per AQS step). Each benchmark runs on the same
// relaxed, sheared 3D state; its argument pairs are (N, threads):
//   BM_FireStep       one strain step of 1e-4 from the same state and its FIRE
//                     minimisation, per force evaluation (`s_per_evaluation`);
//   BM_TeamForcePass  the minimiser's force pass (forces only, records
//                     packed) and its closing barrier, inside one team;
//   BM_TeamBarrier    one barrier of the team alone (N unused).
// BM_FireStep's third argument: 0 forces the team (Fire::TeamPolicy::full),
// 1 lets Fire choose its size (the drivers' way; `team` is its last choice).
#include <benchmark/benchmark.h>
#include <omp.h>

#include "minimisation/aqs/aqs_system.hpp"
#include "minimisation/fire.hpp"
#include "packing.hpp"
#include "team.hpp"

using namespace granflow;

namespace {

aqs::AqsSystem<3> sheared_state(std::int64_t n) {
  Box<3> box{box_length_for<3>(n, 1.4, 0.66), 0.0};
  aqs::AqsSystem<3> s(random_mixture<3>(n, 1.4, box, 7), box, 0.2, Harmonic{1.0});
  s.start();
  minimisation::Fire fire;
  minimisation::MinimiserSettings settings;
  s.minimise(fire, settings);
  for (int k = 0; k < 20; ++k) {
    s.apply_strain(1e-3);
    s.minimise(fire, settings);
  }
  return s;
}

void BM_FireStep(benchmark::State& state) {
  const ThreadCount threads(int(state.range(1)));
  aqs::AqsSystem<3> s = sheared_state(state.range(0));
  minimisation::Fire fire;
  if (state.range(2) == 0) fire.team_policy(minimisation::Fire::TeamPolicy::full);
  minimisation::MinimiserSettings settings;
  const auto start = s.save();
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    s.revert(start);
    state.ResumeTiming();
    s.apply_strain(1e-4);
    evaluations += s.minimise(fire, settings).force_evaluations;
  }
  state.counters["team"] = fire.team_size(omp_get_max_threads());
  state.counters["evaluations"] = benchmark::Counter(double(evaluations), benchmark::Counter::kAvgIterations);
  state.counters["s_per_evaluation"] =
      benchmark::Counter(double(evaluations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_TeamForcePass(benchmark::State& state) {
  const ThreadCount threads(int(state.range(1)));
  aqs::AqsSystem<3> s = sheared_state(state.range(0));
  Particles<3> p = s.particles();
  Box<3> box = s.box();
  PairList<3> list = s.pair_list();
  const Harmonic law{1.0};
  for (auto _ : state) {
    run_team([&](const Team& team) {
      forces_in_team(team, p, box, list, law, 0.0, NoFollowUp{}, false, false);
      team.barrier();
      for (int k = 0; k < 99; ++k) {
        forces_in_team(team, p, box, list, law, 0.0, NoFollowUp{}, true, false);
        team.barrier();
      }
    });
  }
  state.SetItemsProcessed(state.iterations() * 100);
}

void BM_TeamBarrier(benchmark::State& state) {
  const ThreadCount threads(int(state.range(1)));
  for (auto _ : state) {
    run_team([&](const Team& team) {
      for (int k = 0; k < 1000; ++k) team.barrier();
    });
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}

}  // namespace

BENCHMARK(BM_FireStep)
    ->ArgsProduct({{1024, 2048, 4096, 8192}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TeamForcePass)
    ->ArgsProduct({{1024, 2048, 4096, 8192}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_TeamBarrier)->Args({0, 1})->Args({0, 2})->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_MAIN();
