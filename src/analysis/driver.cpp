#include "analysis/driver.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/library_versions.hpp"
#include "analysis/output.hpp"
#include "analysis/run_input.hpp"
#include "config/config.hpp"
#include "io/atomic_write.hpp"
#include "io/io_error.hpp"
#include "io/provenance.hpp"

namespace granflow::analysis {

namespace fs = std::filesystem;

std::set<std::string> parse_parts(const std::string& list) {
  std::set<std::string> parts;
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string name = list.substr(at, comma - at);
    if (!all_parts().count(name))
      throw ConfigError(fmt::format("--only: unknown part '{}'; parts are pdf, spectrum, correlation, vorticity, clusters", name));
    parts.insert(name);
    at = comma + 1;
  }
  return parts;
}

fs::path default_output(const fs::path& first) {
  fs::path p = first;
  return p.replace_extension("").string() + ".analysis.h5";
}

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json options_json(const AnalyzeRequest& q, double r_max) {
  const AnalysisOptions& o = q.options;
  nlohmann::json j;
  j["from_strain"] = number(o.from_strain);
  j["to_strain"] = number(o.to_strain);
  j["parts"] = std::vector<std::string>(o.parts.begin(), o.parts.end());
  j["keep_fields"] = o.keep_fields;
  j["k_max"] = o.k_max;
  j["fit_k_min"] = number(o.fit_k_min);
  j["fit_k_max"] = o.fit_k_max;
  j["nufft_tolerance"] = o.nufft_tolerance;
  j["direct_spectrum"] = o.direct_spectrum;
  j["r_max"] = r_max;
  j["dr"] = o.dr;
  j["xi_r_min"] = o.xi_r_min;
  j["xi_r_max"] = number(o.xi_r_max);
  j["cg_width"] = o.cg_width;
  j["cg_cut"] = o.cg_cut;
  j["theta_c"] = o.theta_c;
  j["pdf_bins"] = o.pdf_bins;
  j["cluster_min_size"] = o.cluster_min_size;
  j["cluster_bootstrap"] = o.cluster_bootstrap;
  return j;
}

// Progress over snapshots: one updating line on a terminal, plain lines
// (at most every 5 s, and the last) otherwise.
class SnapshotProgress {
 public:
  SnapshotProgress(std::size_t total, bool quiet) : total_(total), quiet_(quiet), tty_(isatty(2) != 0) {}
  void update(std::size_t done, const std::string& where) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (!tty_ && done < total_ && std::chrono::duration<double>(now - last_).count() < 5.0) return;
    last_ = now;
    const std::string text = fmt::format("analyze: snapshot {}/{} ({})  {:.1f} s", done, total_, where, elapsed);
    if (tty_) std::fprintf(stderr, "\r%-100s%s", text.c_str(), done == total_ ? "\n" : "");
    else std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

template <int D>
void add_all(Analysis& an, const std::vector<RunInput>& inputs, bool quiet) {
  std::size_t total = 0, done = 0;
  for (const auto& in : inputs) total += in.frames.size();
  SnapshotProgress progress(total, quiet);
  for (std::size_t f = 0; f < inputs.size(); ++f)
    for (std::size_t s = 0; s < inputs[f].frames.size(); ++s) {
      const Snapshot<D> snap = read_snapshot<D>(inputs[f], s);
      an.add(snap, {int(f), inputs[f].frames[s], snap.step, snap.strain, snap.box.offset});
      progress.update(++done, fmt::format("{} frame {}", inputs[f].path.filename().string(), inputs[f].frames[s]));
    }
}

std::string fmt_value(double v, double err = std::nan("")) {
  if (!std::isfinite(v)) return "n/a";
  return std::isfinite(err) ? fmt::format("{:.4g} +- {:.2g}", v, err) : fmt::format("{:.4g}", v);
}

void print_table(const Analysis& an, const Results& r, double seconds) {
  const auto& o = an.options();
  fmt::print("granflow analyze: {} snapshot(s), d = {}, N = {}, L = {:.6g} ({:.2f} s)\n", an.records().size(),
             an.dimension(), an.particles(), an.box_length(), seconds);
  fmt::print("  {:<34} {}\n", "quantity", "value");
  if (o.wants("spectrum")) {
    fmt::print("  {:<34} {}\n", fmt::format("E(k) exponent beta, k in [{:.3g}, {:.3g}]", r.fit_k_min, r.fit_k_max),
               fmt_value(r.beta, r.beta_stderr));
    fmt::print("  {:<34} {}\n", "  beta placed at shell mean |k|", fmt_value(r.beta_mean_k, r.beta_mean_k_stderr));
    fmt::print("  {:<34} {}\n", "  beta placed at shell centres", fmt_value(r.beta_centre, r.beta_centre_stderr));
  }
  if (o.wants("correlation")) {
    fmt::print("  {:<34} {}\n", fmt::format("xi_S from C(r), r in [{:.3g}, {:.3g}] [2 R_S]", r.xi.r_min, r.xi.r_max),
               fmt_value(r.xi.xi, r.xi.xi_stderr));
    fmt::print("  {:<34} {}\n", "xi_S from C_pair [2 R_S]", fmt_value(r.xi_pair.xi, r.xi_pair.xi_stderr));
    fmt::print("  {:<34} {}\n", "xi_S from C_field [2 R_S]", fmt_value(r.xi_field.xi, r.xi_field.xi_stderr));
  }
  if (o.wants("pdf")) {
    const char* names[] = {"x", "y", "z"};
    for (std::size_t a = 0; a < r.du_pdf.size(); ++a)
      fmt::print("  {:<34} {}\n", fmt::format("kurtosis of du_{}", names[a]), fmt_value(r.du_pdf[a].kurtosis));
  }
  if (o.wants("clusters")) {
    const auto& f = r.cluster_fit;
    fmt::print("  {:<34} {}\n", fmt::format("cluster alpha (N_C >= {})", r.clusters.n_min),
               fmt_value(f.alpha, r.clusters.alpha_bootstrap_stderr));
    fmt::print("  {:<34} {}\n", "cluster nu", fmt_value(f.nu, r.clusters.nu_bootstrap_stderr));
    fmt::print("  {:<34} {}\n", "xi_C = nu^(1/d)", fmt_value(r.xi_c));
    fmt::print("  {:<34} {}\n", "multiaxial fraction", fmt_value(r.multiaxial_fraction));
  }
}

void write_summary(const fs::path& path, const Analysis& an, const Results& r, double seconds) {
  nlohmann::json j;
  j["spectrum_exponent"] = number(r.beta);
  j["spectrum_exponent_stderr"] = number(r.beta_stderr);
  j["spectrum_exponent_shell_mean_k"] = number(r.beta_mean_k);
  j["spectrum_exponent_shell_mean_k_stderr"] = number(r.beta_mean_k_stderr);
  j["spectrum_exponent_shell_centre"] = number(r.beta_centre);
  j["spectrum_exponent_shell_centre_stderr"] = number(r.beta_centre_stderr);
  j["spectrum_fit_k_min"] = number(r.fit_k_min);
  j["spectrum_fit_k_max"] = number(r.fit_k_max);
  nlohmann::json windows = nlohmann::json::array();
  for (std::size_t w = 0; w < r.window_beta.size(); ++w)
    windows.push_back({{"k_min", r.window_k_min[w]}, {"k_max", r.window_k_max[w]}, {"shells", r.window_shells[w]},
                       {"exponent", number(r.window_beta[w])}, {"exponent_stderr", number(r.window_beta_stderr[w])}});
  j["spectrum_windows"] = windows;
  j["xi_s"] = number(r.xi.xi);
  j["xi_s_stderr"] = number(r.xi.xi_stderr);
  j["xi_s_r_min"] = number(r.xi.r_min);
  j["xi_s_r_max"] = number(r.xi.r_max);
  j["xi_s_pair"] = number(r.xi_pair.xi);
  j["xi_s_field"] = number(r.xi_field.xi);
  const char* names[] = {"kurtosis_x", "kurtosis_y", "kurtosis_z"};
  for (int a = 0; a < 3; ++a)
    j[names[a]] = a < int(r.du_pdf.size()) ? number(r.du_pdf[a].kurtosis) : nlohmann::json();
  j["cluster_alpha"] = number(r.cluster_fit.alpha);
  j["cluster_nu"] = number(r.cluster_fit.nu);
  j["cluster_alpha_stderr"] = number(r.clusters.alpha_bootstrap_stderr);
  j["cluster_nu_stderr"] = number(r.clusters.nu_bootstrap_stderr);
  j["cluster_fit_min_size"] = r.clusters.n_min;
  j["cluster_ks_distance"] = number(r.clusters.ks_distance);
  j["xi_c"] = number(r.xi_c);
  j["multiaxial_fraction"] = number(r.multiaxial_fraction);
  j["snapshots"] = an.records().size();
  j["seconds"] = seconds;
  j["seconds_spectrum"] = an.timings().spectrum;
  j["seconds_correlation"] = an.timings().correlation;
  j["seconds_vorticity"] = an.timings().vorticity;
  j["seconds_clusters"] = an.timings().clusters;
  write_text_atomically(path, j.dump(2) + "\n");
}

}  // namespace

int run_analyze(AnalyzeRequest q) {
  const auto t0 = std::chrono::steady_clock::now();
  if (q.inputs.empty()) throw ConfigError("give at least one run file");
  if (!q.only.empty()) q.options.parts = parse_parts(q.only);
  if (q.output.empty()) q.output = default_output(q.inputs.front());
  for (const fs::path& p : {q.output, q.summary_json})
    if (!p.empty() && fs::exists(p) && !q.overwrite)
      throw IoError(fmt::format("'{}' exists; pass --overwrite to replace it", p.string()));
  std::vector<NamedPath> inputs_named;
  for (const fs::path& in : q.inputs) inputs_named.push_back({in, "an input"});
  refuse_clashes({{q.output, "-o"}, {q.summary_json, "--summary-json"}}, inputs_named);
  if (q.options.from_strain > q.options.to_strain)
    throw ConfigError(fmt::format("--from-strain {:g} is above --to-strain {:g}", q.options.from_strain,
                                  q.options.to_strain));
  if (q.threads < 0) throw ConfigError("--threads must be >= 1");
  if (q.threads > 0) omp_set_num_threads(q.threads);

  std::vector<RunInput> inputs;
  for (const fs::path& p : q.inputs) {
    inputs.push_back(open_run_input(p, q.options.from_strain, q.options.to_strain));
    const RunInput& a = inputs.front();
    const RunInput& b = inputs.back();
    if (b.dimension != a.dimension || b.particles != a.particles || b.box_length != a.box_length ||
        b.mean_diameter != a.mean_diameter)
      throw IoError(fmt::format(
          "'{}' (d = {}, N = {}, L = {:g}, d_m = {:g}) cannot pool with '{}' (d = {}, N = {}, L = {:g}, d_m = {:g})",
          b.path.string(), b.dimension, b.particles, b.box_length, b.mean_diameter, a.path.string(), a.dimension,
          a.particles, a.box_length, a.mean_diameter));
  }
  const RunInput& first = inputs.front();
  const AnalysisOptions options = with_mean_diameter(q.options, first.mean_diameter, q.lengths_given);
  Analysis an(options, first.dimension, first.box_length, first.particles, first.mean_diameter);  // validates the options
  if (first.dimension == 3) add_all<3>(an, inputs, q.quiet);
  else add_all<2>(an, inputs, q.quiet);
  const Results r = an.results();

  OutputMeta meta;
  for (const auto& in : inputs) {
    meta.inputs.push_back(fs::absolute(in.path).string());
    meta.input_modes.push_back(in.mode);
  }
  meta.options_json = options_json(q, an.r_max()).dump(2);
  meta.provenance = provenance(q.command_line, omp_get_max_threads());
  for (auto& v : library_versions()) meta.provenance.push_back(std::move(v));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_analysis_file(q.output, an, r, meta);
  if (!q.summary_json.empty()) write_summary(q.summary_json, an, r, seconds);
  print_table(an, r, seconds);
  fmt::print("wrote '{}'\n", q.output.string());
  return 0;
}

}  // namespace granflow::analysis
