#include <memory>

#include "analysis/driver.hpp"
#include "cli/commands.hpp"

namespace granflow::cli {

void add_analyze_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto q = std::make_shared<analysis::AnalyzeRequest>();
  q->command_line = command_line;
  auto& o = q->options;
  CLI::App* cmd = app.add_subcommand("analyze", "Spectrum, correlations, vorticity and clusters of run files");
  cmd->add_option("run_files", q->inputs, "granflow run files (MD or AQS); several pool into one result")->required();
  cmd->add_option("-o,--output", q->output, "analysis file to write (default: RUN.analysis.h5 next to the first input)");
  cmd->add_option("--from-strain", o.from_strain, "first strain analysed");
  cmd->add_option("--to-strain", o.to_strain, "last strain analysed");
  cmd->add_option("--only", q->only, "comma-separated parts: pdf,spectrum,correlation,vorticity,clusters");
  cmd->add_flag("--keep-fields", o.keep_fields, "store per-snapshot coarse-grained fields and cluster labels");
  cmd->add_option("--threads", q->threads, "OpenMP and FFTW threads (default: all cores)");
  cmd->add_option("--summary-json", q->summary_json, "write the fitted numbers and timings as JSON");
  cmd->add_flag("--overwrite", q->overwrite, "replace an existing output / summary");
  cmd->add_flag("--quiet", q->quiet, "no progress lines");
  cmd->add_option("--k-max", o.k_max, "largest shell centre of the spectrum [1/length]")->capture_default_str();
  cmd->add_option("--fit-k-min", o.fit_k_min, "fit range of E(k) ~ k^beta, lower end (default 2 pi / L)");
  cmd->add_option("--fit-k-max", o.fit_k_max, "fit range of E(k) ~ k^beta, upper end")->capture_default_str();
  cmd->add_option("--nufft-tolerance", o.nufft_tolerance, "accuracy of the fast spectrum")->capture_default_str();
  cmd->add_flag("--direct-spectrum", o.direct_spectrum, "use the direct sum over particles (slow reference)");
  cmd->add_option("--r-max", o.r_max, "range of C(r) (default L / 2)");
  cmd->add_option("--dr", o.dr, "bin width of C(r)")->capture_default_str();
  cmd->add_option("--xi-r-min", o.xi_r_min, "start of the exponential tail fit of C(r)")->capture_default_str();
  cmd->add_option("--cg-cut", o.cg_cut, "truncation radius of the coarse-graining kernel")->capture_default_str();
  cmd->add_option("--theta-c", o.theta_c, "vortex-cluster angle threshold in radians, in (0, pi)")->capture_default_str();
  cmd->add_option("--cluster-min-size", o.cluster_min_size,
                  "smallest cluster size in the likelihood fit (0: chosen by the Kolmogorov-Smirnov distance)")
      ->capture_default_str();
  cmd->add_option("--cluster-bootstrap", o.cluster_bootstrap,
                  "bootstrap replicates over snapshots for the cluster fit's errors")
      ->capture_default_str();
  cmd->callback([&action, q, cmd] {
    for (const char* flag : {"--k-max", "--fit-k-max", "--xi-r-min", "--cg-cut"})
      if (cmd->count(flag) > 0) q->lengths_given.insert(flag);
    action = [q] { return analysis::run_analyze(*q); };
  });
}

}  // namespace granflow::cli
