// The output rules every driver follows: an existing run file, checkpoint
// or summary is refused unless --overwrite (start again) or --resume
// (continue from the checkpoint, made by the same config).
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "config/config.hpp"
#include "io/atomic_write.hpp"
#include "io/records.hpp"
#include "run/driver_options.hpp"

namespace granflow::run {

// The checkpoint that belongs to a run file: RUN.h5 -> RUN.checkpoint.h5.
std::filesystem::path checkpoint_path_for(const std::filesystem::path& output);

// Checks --threads and the flags that exclude each other, then sets the
// OpenMP thread count.
void apply_thread_option(const DriverOptions& options);

// Refuses outputs that would be overwritten (IoError) and a resume of
// another config (ConfigError naming the keys); with --resume returns the
// checkpoint to continue from. Keys in `ignored` may differ on resume.
std::optional<io::Checkpoint> prepare_outputs(const DriverOptions& options, const Config& config,
                                              const std::vector<std::string>& ignored = {"output.checkpoint_every"});

// The record a resumed run adds to its provenance.
io::ResumeRecord resume_record(const DriverOptions& options);

// One log line on stderr unless quiet.
void log_line(const DriverOptions& options, const std::string& text);

}  // namespace granflow::run
