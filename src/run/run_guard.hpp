// Never a silently wrong state, never a lost run: the finiteness checks a
// driver makes before it trusts or saves a state, and the checkpoint save.
#pragma once
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "errors.hpp"
#include "io/records.hpp"
#include "io/run_file.hpp"
#include "particles.hpp"

namespace granflow::run {

// What a non-finite stop leaves behind, for its message.
std::string kept_checkpoint_note(const std::filesystem::path& checkpoint);

// Throws NonFiniteError naming the step and the particle (by tag) when a
// position, velocity or force is not finite.
template <int D>
void check_finite_state(const Particles<D>& p, std::int64_t step, const std::filesystem::path& checkpoint) {
  if (auto i = first_non_finite(p))
    throw NonFiniteError(
        fmt::format("the run went non-finite at step {}: particle {} (tag) has a non-finite "
                    "position, velocity or force; {}",
                    step, p.tag[*i], kept_checkpoint_note(checkpoint)));
}

// The same for the sampled energies and pressure (a runaway particle
// overflows them before its coordinates): names the fastest particle.
template <int D>
void check_finite_sums(const Particles<D>& p, std::int64_t step, const std::filesystem::path& checkpoint,
                       const StateObservables& obs) {
  if (std::isfinite(obs.kinetic_energy) && std::isfinite(obs.potential_energy) && std::isfinite(obs.pressure)) return;
  check_finite_state(p, step, checkpoint);
  std::size_t fastest = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (norm2(p.velocity[i]) > norm2(p.velocity[fastest])) fastest = i;
  throw NonFiniteError(
      fmt::format("the run went non-finite at step {}: the energies overflowed (fastest particle {} "
                  "(tag)); {}",
                  step, p.tag[fastest], kept_checkpoint_note(checkpoint)));
}

// Flushes the run file, then writes checkpoint c with the particle arrays
// `arrays` atomically, with the writer's counters and the config: the two
// always agree.
void save_checkpoint(io::Checkpoint c, const io::CheckpointArrays& arrays, io::RunFileWriter& writer,
                     const std::filesystem::path& path, const std::string& config_toml);

}  // namespace granflow::run
