#include "analysis/driver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>

#include "analysis/library_versions.hpp"
#include "analysis/output.hpp"
#include "analysis/run_input.hpp"
#include "errors.hpp"
#include "io/atomic_write.hpp"
#include "io/io_error.hpp"
#include "io/provenance.hpp"

namespace granflow::analysis {

namespace fs = std::filesystem;

fs::path default_output(const fs::path& first) {
  fs::path p = first;
  return p.replace_extension("").string() + ".analysis.h5";
}

namespace {

template <int D>
void add_all(Pipeline& pipeline, const std::vector<RunInput>& inputs, const SnapshotProgress& progress) {
  std::size_t total = 0, done = 0;
  for (const auto& in : inputs) total += in.frames.size();
  for (std::size_t f = 0; f < inputs.size(); ++f)
    for (std::size_t s = 0; s < inputs[f].frames.size(); ++s) {
      const Snapshot<D> snap = read_snapshot<D>(inputs[f], s);
      pipeline.add(snap, {int(f), inputs[f].frames[s], snap.step, snap.strain, snap.box.offset});
      if (progress)
        progress(++done, total, fmt::format("{} frame {}", inputs[f].path.filename().string(), inputs[f].frames[s]));
    }
}

std::vector<RunInput> open_inputs(const AnalyzeRequest& q) {
  std::vector<RunInput> inputs;
  for (const fs::path& p : q.inputs) {
    inputs.push_back(open_run_input(p, q.options.from_strain, q.options.to_strain));
    const RunInput& a = inputs.front();
    const RunInput& b = inputs.back();
    if (b.dimension != a.dimension || b.particles != a.particles || b.box_length != a.box_length ||
        b.mean_diameter != a.mean_diameter)
      throw io::IoError(fmt::format(
          "'{}' (d = {}, N = {}, L = {:g}, d_m = {:g}) cannot pool with '{}' (d = {}, N = {}, L = {:g}, d_m = {:g})",
          b.path.string(), b.dimension, b.particles, b.box_length, b.mean_diameter, a.path.string(), a.dimension,
          a.particles, a.box_length, a.mean_diameter));
  }
  return inputs;
}

}  // namespace

AnalyzeOutcome run_analyze(AnalyzeRequest q, const SnapshotProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (q.inputs.empty()) throw UsageError("give at least one run file");
  if (q.output.empty()) q.output = default_output(q.inputs.front());
  for (const fs::path& p : {q.output, q.summary_json})
    if (!p.empty() && fs::exists(p) && !q.overwrite)
      throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace it", p.string()));
  std::vector<io::NamedPath> inputs_named;
  for (const fs::path& in : q.inputs) inputs_named.push_back({in, "an input"});
  io::refuse_clashes({{q.output, "-o"}, {q.summary_json, "--summary-json"}}, inputs_named);

  const std::vector<RunInput> inputs = open_inputs(q);
  const RunInput& first = inputs.front();
  const AnalysisOptions options = with_mean_diameter(q.options, first.mean_diameter, q.lengths_given);
  AnalyzeOutcome out{Pipeline(options, first.dimension, first.box_length, first.particles, first.mean_diameter),
                     q.output, 0};
  if (first.dimension == 3)
    add_all<3>(out.pipeline, inputs, progress);
  else
    add_all<2>(out.pipeline, inputs, progress);
  out.pipeline.finish();

  OutputMeta meta;
  for (const auto& in : inputs) {
    meta.inputs.push_back(fs::absolute(in.path).string());
    meta.input_modes.push_back(in.mode);
  }
  meta.options_json = options_json(options, out.pipeline.setup().r_max).dump(2);  // as used: defaults in this d_m
  meta.provenance = io::provenance(q.command_line, omp_get_max_threads());
  for (auto& v : library_versions()) meta.provenance.push_back(std::move(v));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_analysis_file(q.output, out.pipeline, meta);
  if (!q.summary_json.empty())
    io::write_text_atomically(q.summary_json, analysis_summary(out.pipeline, out.seconds).dump(2) + "\n");
  return out;
}

}  // namespace granflow::analysis
