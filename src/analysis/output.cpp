#include "analysis/output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <system_error>

#include "analysis/spectrum_fit.hpp"
#include "io/atomic_write.hpp"
#include "io/format_version.hpp"
#include "io/h5.hpp"

namespace granflow::analysis {

namespace {

std::string units(double d_m) {
  return fmt::format(
      "code units: lengths in 2 R_S = 1 (d_m = {:g}), wavenumbers in 1/length, mass m = 1, times as in the run "
      "file; e(k) = (rho_0/2)|du_hat|^2 with rho_0 = N/L^d",
      d_m);
}

void vec1(hid_t g, const std::string& name, const std::vector<double>& v) {
  h5::write_dataset<double>(g, name, {v.size()}, v);
}

std::vector<std::string> axis_names(int components) {
  return components == 1 ? std::vector<std::string>{"z"} : std::vector<std::string>{"x", "y", "z"};
}

void write_pdf(hid_t loc, const std::string& path, const std::vector<Pdf>& pdfs,
               const std::vector<std::vector<PowerSums>>& moments) {
  const h5::Group g = h5::create_group(loc, path);
  const auto names = axis_names(int(pdfs.size()) == 2 ? 3 : int(pdfs.size()));
  for (std::size_t a = 0; a < pdfs.size(); ++a) {
    const Pdf& p = pdfs[a];
    const h5::Group c = h5::create_group(g, names[a]);
    vec1(c, "x", p.centre);
    vec1(c, "pdf", p.density);
    vec1(c, "gaussian", p.gaussian);
    vec1(c, "x_scaled", p.scaled_centre);
    vec1(c, "pdf_scaled", p.scaled_density);
    vec1(c, "gaussian_scaled", p.scaled_gaussian);
    h5::write_attribute(c, "mean", p.mean);
    h5::write_attribute(c, "std", p.std);
    h5::write_attribute(c, "kurtosis", p.kurtosis);
    h5::write_attribute(c, "count", p.count);
  }
  // Raw power sums [snapshot, component, n/x/x^2/x^3/x^4]: they add exactly.
  std::vector<double> flat;
  for (const auto& row : moments)
    for (const PowerSums& s : row) flat.insert(flat.end(), s.s.begin(), s.s.end());
  h5::write_dataset<double>(g, "power_sums", {moments.size(), pdfs.size(), 5}, flat);
  h5::write_attribute(g, "kurtosis_definition", std::string("<(x-mu)^4>/<(x-mu)^2>^2 (Gaussian: 3)"));
}

}  // namespace

void write_analysis_file(const std::filesystem::path& path, const Analysis& an, const Results& r,
                         const OutputMeta& meta) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    h5::File file = h5::create_file(tmp, true);
    write_format_version(file);
    const AnalysisOptions& o = an.options();
    const int d = an.dimension();
    {
      const h5::Group prov = h5::create_group(file, "/granflow/provenance", true);
      h5::write_string_dataset(prov, "options", meta.options_json);
      h5::write_attribute(prov, "mode", std::string("analyze"));
      h5::write_attribute(prov, "inputs", meta.inputs);
      h5::write_attribute(prov, "input_modes", meta.input_modes);
      for (const auto& [k, v] : meta.provenance) h5::write_attribute(prov, k, v);
    }
    const h5::Group root = h5::create_group(file, "/analysis", true);
    h5::write_attribute(root, "units", units(an.mean_diameter()));
    h5::write_attribute(root, "mean_diameter", an.mean_diameter());
    h5::write_attribute(root, "dimension", d);
    h5::write_attribute(root, "box_length", an.box_length());
    h5::write_attribute(root, "particles", an.particles());
    h5::write_attribute(root, "snapshots", std::int64_t(an.records().size()));
    {
      const h5::Group g = h5::create_group(root, "snapshots");
      std::vector<std::int64_t> input, frame, step;
      std::vector<double> strain, offset;
      for (const auto& s : an.records()) {
        input.push_back(s.input);
        frame.push_back(s.frame);
        step.push_back(s.step);
        strain.push_back(s.strain);
        offset.push_back(s.offset);
      }
      const hsize_t n = input.size();
      h5::write_dataset<std::int64_t>(g, "input", {n}, input);
      h5::write_dataset<std::int64_t>(g, "frame", {n}, frame);
      h5::write_dataset<std::int64_t>(g, "step", {n}, step);
      h5::write_dataset<double>(g, "strain", {n}, strain);
      h5::write_dataset<double>(g, "lees_edwards_offset", {n}, offset);
    }
    if (o.wants("spectrum")) {
      const h5::Group g = h5::create_group(root, "spectrum", true);
      vec1(g, "k", r.k);
      vec1(g, "k_mean", r.k_mean);
      h5::write_dataset<std::int64_t>(g, "wavevectors", {r.k_count.size()}, r.k_count);
      vec1(g, "e", r.e);
      vec1(g, "E", r.E);
      {
        const h5::Group w = h5::create_group(g, "windows", true);
        vec1(w, "k_min", r.window_k_min);
        vec1(w, "k_max", r.window_k_max);
        h5::write_dataset<std::int64_t>(w, "shells", {r.window_shells.size()}, r.window_shells);
        vec1(w, "exponent", r.window_beta);
        vec1(w, "exponent_stderr", r.window_beta_stderr);
        const h5::Group l = h5::create_group(g, "local_slope", true);
        vec1(l, "k", r.local_k);
        vec1(l, "slope", r.local_slope);
        h5::write_attribute(l, "definition", std::string("primary estimator over shells m - 1, m, m + 1; k of shell m"));
      }
      std::vector<double> e_sum;
      std::vector<std::int64_t> count;
      for (const auto& row : an.shell_rows()) {
        e_sum.insert(e_sum.end(), row.e_sum.begin(), row.e_sum.end());
        count.insert(count.end(), row.count.begin(), row.count.end());
      }
      const hsize_t s = an.shell_rows().size(), m = an.shells();
      h5::write_dataset<double>(g, "shell_e_sum", {s, m}, e_sum);
      h5::write_dataset<std::int64_t>(g, "shell_count", {s, m}, count);
      std::vector<double> q_sum, bin_q_sum;
      std::vector<std::int64_t> bin_count;
      for (const auto& row : an.shell_rows()) {
        q_sum.insert(q_sum.end(), row.q_sum.begin(), row.q_sum.end());
        bin_count.insert(bin_count.end(), row.bin_count.begin(), row.bin_count.end());
        bin_q_sum.insert(bin_q_sum.end(), row.bin_q_sum.begin(), row.bin_q_sum.end());
      }
      const hsize_t bins = m * kShellBins;
      h5::write_dataset<double>(g, "shell_q_sum", {s, m}, q_sum);
      h5::write_dataset<std::int64_t>(g, "shell_bin_count", {s, bins}, bin_count);
      h5::write_dataset<double>(g, "shell_bin_q_sum", {s, bins}, bin_q_sum);
      h5::write_attribute(g, "exponent", r.beta);
      h5::write_attribute(g, "exponent_stderr", r.beta_stderr);
      h5::write_attribute(g, "exponent_method", estimator_name(SpectrumEstimator::shell_average));
      h5::write_attribute(g, "exponent_stderr_method", r.beta_stderr_method);
      h5::write_attribute(g, "exponent_shell_mean_k", r.beta_mean_k);
      h5::write_attribute(g, "exponent_shell_mean_k_stderr", r.beta_mean_k_stderr);
      h5::write_attribute(g, "exponent_shell_centre", r.beta_centre);
      h5::write_attribute(g, "exponent_shell_centre_stderr", r.beta_centre_stderr);
      h5::write_attribute(g, "fit_k_min", r.fit_k_min);
      h5::write_attribute(g, "fit_k_max", r.fit_k_max);
      h5::write_attribute(g, "fit_shells", r.fit_shells);
      h5::write_attribute(g, "method", std::string(o.direct_spectrum ? "direct sum" : "type-1 NUFFT (ES kernel, FFTW)"));
      h5::write_attribute(g, "nufft_tolerance", o.nufft_tolerance);
      h5::write_attribute(g, "E_definition", std::string(d == 3 ? "4 pi k^2 e(k)" : "2 pi k e(k)"));
    }
    if (o.wants("correlation")) {
      const h5::Group g = h5::create_group(root, "correlation", true);
      vec1(g, "r", r.r);
      vec1(g, "C", r.c);
      vec1(g, "C_stderr", r.c_stderr);
      vec1(g, "C_pair", r.c_pair);
      vec1(g, "C_pair_stderr", r.c_pair_stderr);
      if (!r.c_field.empty()) vec1(g, "C_field", r.c_field);
      std::vector<double> dot;
      std::vector<std::int64_t> count;
      std::vector<double> u2;
      for (const auto& row : an.pair_rows()) {
        dot.insert(dot.end(), row.dot_sum.begin(), row.dot_sum.end());
        count.insert(count.end(), row.count.begin(), row.count.end());
        u2.push_back(row.u2_sum);
      }
      const hsize_t s = an.pair_rows().size(), b = r.r.size();
      h5::write_dataset<double>(g, "pair_dot_sum", {s, b}, dot);
      h5::write_dataset<std::int64_t>(g, "pair_count", {s, b}, count);
      h5::write_dataset<double>(g, "u2_sum", {s}, u2);
      h5::write_attribute(g, "xi_s", r.xi.xi);
      h5::write_attribute(g, "xi_s_stderr", r.xi.xi_stderr);
      h5::write_attribute(g, "xi_s_points", r.xi.points);
      h5::write_attribute(g, "xi_s_r_min", r.xi.r_min);
      h5::write_attribute(g, "xi_s_r_max", r.xi.r_max);
      h5::write_attribute(g, "xi_s_method", std::string("exponential fit of C(r) weighted by the bin errors, from "
                                                        "--xi-r-min to where C falls below 2 standard errors"));
      h5::write_attribute(g, "xi_s_pair", r.xi_pair.xi);
      h5::write_attribute(g, "xi_s_pair_stderr", r.xi_pair.xi_stderr);
      h5::write_attribute(g, "C_definition", std::string("sum_(i!=j) du_i . du_j delta(r - r_ij) / (N rho V_shell <|du|^2>)"));
      h5::write_attribute(g, "C_field_definition",
                          std::string("inverse transform of |du_hat|^2 - N <|du|^2> over the shells, normalised as C"));
      h5::write_attribute(g, "xi_s_field", r.xi_field.xi);
      h5::write_attribute(g, "xi_s_field_stderr", r.xi_field.xi_stderr);
      h5::write_attribute(g, "r_max", an.r_max());
      h5::write_attribute(g, "dr", o.dr);
    }
    if (o.wants("pdf")) {
      write_pdf(root, "pdf/du", r.du_pdf, an.du_moment_rows());
      write_pdf(root, "pdf/omega", r.omega_pdf, an.omega_moment_rows());
    }
    if (o.wants("vorticity")) {
      const h5::Group g = h5::create_group(root, "vorticity", true);
      h5::write_attribute(g, "kernel", std::string("Psi(r) = exp(-|r|^2 / width^2), truncated at cut"));
      h5::write_attribute(g, "width", o.cg_width);
      h5::write_attribute(g, "cut", o.cg_cut);
      h5::write_attribute(g, "components", std::string(d == 3 ? "x y z" : "z (scalar)"));
      if (!r.omega_pdf.empty()) {
        std::vector<double> stds;
        for (const Pdf& p : r.omega_pdf) stds.push_back(p.std);
        h5::write_attribute(g, "omega_std", stds);
      }
    }
    if (o.wants("clusters")) {
      const h5::Group g = h5::create_group(root, "clusters", true);
      vec1(g, "size_edges", r.size_edges);
      vec1(g, "N_C", r.size_centre);
      vec1(g, "P", r.size_pdf);
      vec1(g, "psi", r.psi_of_size);
      h5::write_dataset<std::int64_t>(g, "size_count", {an.cluster_size_count().size()}, an.cluster_size_count());
      vec1(g, "psi_sum", an.cluster_psi_sum());
      const auto& f = r.cluster_fit;
      h5::write_attribute(g, "alpha", f.alpha);
      h5::write_attribute(g, "alpha_stderr", f.alpha_stderr);
      h5::write_attribute(g, "nu", f.nu);
      h5::write_attribute(g, "nu_stderr", f.nu_stderr);
      h5::write_attribute(g, "fit_converged", int(f.converged));
      h5::write_attribute(g, "fit_min_size", r.clusters.n_min);
      h5::write_attribute(g, "fit_min_size_method", std::string(r.clusters.n_min_chosen ? "Kolmogorov-Smirnov distance (Clauset, Shalizi and Newman 2009)" : "given (--cluster-min-size)"));
      h5::write_attribute(g, "ks_distance", r.clusters.ks_distance);
      h5::write_attribute(g, "alpha_bootstrap_stderr", r.clusters.alpha_bootstrap_stderr);
      h5::write_attribute(g, "nu_bootstrap_stderr", r.clusters.nu_bootstrap_stderr);
      h5::write_attribute(g, "bootstrap_replicates", r.clusters.bootstrap_replicates);
      h5::write_attribute(g, "xi_c", r.xi_c);
      h5::write_attribute(g, "theta_c", o.theta_c);
      h5::write_attribute(g, "psi_c", std::cos(o.theta_c));
      h5::write_attribute(g, "multiaxial_fraction", r.multiaxial_fraction);
      h5::write_attribute(g, "multiaxial_definition", std::string("fraction of clusters with N_C >= 2 and psi < psi_c"));
      h5::write_attribute(g, "multiaxial_count", an.multiaxial_count());
      h5::write_attribute(g, "clusters_2plus", an.clusters_2plus());
      h5::write_attribute(g, "clusters", r.cluster_count);
      h5::write_attribute(g, "mean_size", r.mean_cluster_size);
    }
    if (o.keep_fields) {
      const h5::Group g = h5::create_group(root, "fields", true);
      h5::write_attribute(g, "order", std::string("tag order, as the run file"));
      const hsize_t n = an.particles(), w = d == 3 ? 3 : 1;
      for (std::size_t s = 0; s < an.kept_fields().size(); ++s) {
        const KeptFields& k = an.kept_fields()[s];
        const h5::Group f = h5::create_group(g, fmt::format("snapshot_{:05}", s));
        h5::write_dataset<double>(f, "rho", {n}, k.rho);
        h5::write_dataset<double>(f, "du", {n, hsize_t(d)}, k.du);
        if (w == 3) h5::write_dataset<double>(f, "omega", {n, 3}, k.omega);
        else h5::write_dataset<double>(f, "omega", {n}, k.omega);
        h5::write_dataset<std::int64_t>(f, "cluster_label", {n}, k.label);
      }
    }
    if (!file.close()) throw IoError(fmt::format("cannot close '{}'", path.string()));
  });
}

}  // namespace granflow::analysis
