// spectrum, correlation, vorticity and clusters on numpy frames: the
// analyze pipeline's own accumulators and functions, fed the frames the
// arrays hold, so the numbers are those of `granflow analyze` on the same
// frames. The work runs with the GIL released.
#include <pybind11/pybind11.h>

#include <optional>

#include "analysis/cluster_accumulator.hpp"
#include "analysis/coarse_grain.hpp"
#include "analysis/correlation_accumulator.hpp"
#include "analysis/pipeline.hpp"
#include "analysis/spectrum_accumulator.hpp"
#include "analysis_options.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "team.hpp"

namespace granflow::python {

namespace {

using namespace pybind11::literals;
using analysis::Part;
using analysis::Snapshot;

// The frames of one call with the options resolved for their d_m.
template <int D>
struct Frames {
  std::vector<Snapshot<D>> snapshots;
  analysis::AnalysisOptions options;
  double mean_diameter = 0;

  double L() const { return snapshots.front().box.L; }
  std::int64_t particles() const { return std::int64_t(snapshots.front().size()); }
  // The pipeline of these options on this box (checks them as analyze does).
  analysis::Pipeline pipeline() const { return analysis::Pipeline(options, D, L(), particles(), mean_diameter); }
};

template <int D>
Frames<D> frames(const FrameArguments& a, const FrameShape& shape, const AnalysisCall& call) {
  Frames<D> f{snapshots<D>(a, shape), {}, 0};
  f.mean_diameter = mean_diameter(f.snapshots.front().radius);
  f.options = resolved(call, f.mean_diameter);
  return f;
}

// All frames through one pipeline, pooled as analyze pools a run's frames,
// on `threads` and without the GIL.
template <int D>
analysis::Pipeline pooled(const Frames<D>& f, int threads) {
  py::gil_scoped_release released;
  const ThreadCount count(threads);
  analysis::Pipeline p = f.pipeline();
  for (std::size_t i = 0; i < f.snapshots.size(); ++i)
    p.add(f.snapshots[i], {0, std::int64_t(i), 0, 0, f.snapshots[i].box.offset});
  p.finish();
  return p;
}

// Calls body<D>(frames) for the frames' dimension; body runs without the GIL.
template <template <int> class Body>
py::dict dispatch(const FrameArguments& a, const py::kwargs& kwargs, const analysis::Parts& parts, bool takes_method) {
  const FrameShape shape = frame_shape(a);
  const AnalysisCall call = analysis_call(kwargs, parts, takes_method);
  if (shape.dimension == 3) return Body<3>::run(frames<3>(a, shape, call), shape, call.threads);
  return Body<2>::run(frames<2>(a, shape, call), shape, call.threads);
}

py::dict tail_fit(const analysis::TailFit& t) {
  return py::dict("xi"_a = t.xi, "xi_stderr"_a = t.xi_stderr, "points"_a = t.points, "r_min"_a = t.r_min,
                  "r_max"_a = t.r_max);
}

template <int D>
struct SpectrumBody {
  static py::dict run(const Frames<D>& f, const FrameShape&, int threads) {
    const analysis::Pipeline p = pooled(f, threads);
    const analysis::SpectrumResults& r = p.find<analysis::SpectrumAccumulator>()->results();
    return py::dict(
        "k"_a = to_numpy(r.k), "k_mean"_a = to_numpy(r.k_mean), "wavevectors"_a = to_numpy(r.k_count),
        "e"_a = to_numpy(r.e), "E"_a = to_numpy(r.E), "exponent"_a = r.beta, "exponent_stderr"_a = r.beta_stderr,
        "exponent_stderr_method"_a = r.beta_stderr_method, "exponent_shell_mean_k"_a = r.beta_mean_k,
        "exponent_shell_mean_k_stderr"_a = r.beta_mean_k_stderr, "exponent_shell_centre"_a = r.beta_centre,
        "exponent_shell_centre_stderr"_a = r.beta_centre_stderr, "fit_k_min"_a = r.fit_k_min,
        "fit_k_max"_a = r.fit_k_max, "fit_shells"_a = r.fit_shells,
        "windows"_a = py::dict("k_min"_a = to_numpy(r.window_k_min), "k_max"_a = to_numpy(r.window_k_max),
                               "shells"_a = to_numpy(r.window_shells), "exponent"_a = to_numpy(r.window_beta),
                               "exponent_stderr"_a = to_numpy(r.window_beta_stderr)),
        "local_slope"_a = py::dict("k"_a = to_numpy(r.local_k), "slope"_a = to_numpy(r.local_slope)),
        "method"_a = f.options.direct_spectrum ? "direct" : "fast", "snapshots"_a = f.snapshots.size());
  }
};

template <int D>
struct CorrelationBody {
  static py::dict run(const Frames<D>& f, const FrameShape&, int threads) {
    const analysis::Pipeline p = pooled(f, threads);
    const analysis::CorrelationResults& r = p.find<analysis::CorrelationAccumulator>()->results();
    return py::dict("r"_a = to_numpy(r.r), "C"_a = to_numpy(r.c), "C_stderr"_a = to_numpy(r.c_stderr),
                    "C_pair"_a = to_numpy(r.c_pair), "C_pair_stderr"_a = to_numpy(r.c_pair_stderr),
                    "C_field"_a = to_numpy(r.c_field), "xi_s"_a = tail_fit(r.xi), "xi_s_pair"_a = tail_fit(r.xi_pair),
                    "xi_s_field"_a = tail_fit(r.xi_field), "r_max"_a = p.setup().r_max, "dr"_a = f.options.dr,
                    "snapshots"_a = f.snapshots.size());
  }
};

// (F, N, ...) arrays of per-frame vectors, without the frame axis for one frame.
template <class T>
py::array_t<T> per_frame(const std::vector<std::vector<T>>& rows, const FrameShape& shape,
                         std::vector<py::ssize_t> tail) {
  std::vector<T> flat;
  for (const auto& row : rows) flat.insert(flat.end(), row.begin(), row.end());
  if (!shape.single) tail.insert(tail.begin(), py::ssize_t(rows.size()));
  return to_numpy(flat, tail);
}

template <int D>
struct VorticityBody {
  static py::dict run(const Frames<D>& f, const FrameShape& shape, int threads) {
    std::vector<std::vector<double>> rho, du, omega;
    {
      py::gil_scoped_release released;
      const ThreadCount count(threads);
      f.pipeline();  // the CLI's checks of the options against the box
      for (const Snapshot<D>& s : f.snapshots) {
        analysis::CoarseFields<D> c = analysis::coarse_grain(s, f.options.cg_width, f.options.cg_cut);
        rho.push_back(std::move(c.rho));
        du.emplace_back();
        for (const auto& v : c.du) du.back().insert(du.back().end(), v.c.begin(), v.c.end());
        omega.push_back(std::move(c.omega));
      }
    }
    const auto n = py::ssize_t(shape.particles);
    return py::dict(
        "rho"_a = per_frame(rho, shape, {n}), "du"_a = per_frame(du, shape, {n, D}),
        "omega"_a = per_frame(omega, shape, D == 3 ? std::vector<py::ssize_t>{n, 3} : std::vector<py::ssize_t>{n}),
        "width"_a = f.options.cg_width, "cut"_a = f.options.cg_cut);
  }
};

template <int D>
struct ClusterBody {
  static py::dict run(const Frames<D>& f, const FrameShape& shape, int threads) {
    std::vector<analysis::Clusters> each;
    std::optional<analysis::ClusterAccumulator> pooled_sizes;
    {
      py::gil_scoped_release released;
      const ThreadCount count(threads);
      pooled_sizes.emplace(f.pipeline().setup());
      for (const Snapshot<D>& s : f.snapshots) {
        // What Pipeline::add does for an accumulator that needs clusters.
        const analysis::CoarseFields<D> fields = analysis::coarse_grain(s, f.options.cg_width, f.options.cg_cut);
        each.push_back(analysis::vortex_clusters(s, fields.omega, f.options.theta_c));
        pooled_sizes->add(analysis::SnapshotView<D>{s, &fields, &each.back()});
      }
      pooled_sizes->finish({});
    }
    std::vector<std::vector<std::int64_t>> labels;
    py::list sizes, psi;
    for (const analysis::Clusters& c : each) {
      labels.push_back(c.label);
      sizes.append(to_numpy(c.size));
      psi.append(to_numpy(c.psi));
    }
    const analysis::ClusterResults& r = pooled_sizes->results();
    const auto& fit = r.clusters.fit;
    return py::dict(
        "label"_a = per_frame(labels, shape, {py::ssize_t(shape.particles)}),
        "size"_a = shape.single ? sizes[0] : py::object(sizes), "psi"_a = shape.single ? psi[0] : py::object(psi),
        "size_edges"_a = to_numpy(r.size_edges), "N_C"_a = to_numpy(r.size_centre), "P"_a = to_numpy(r.size_pdf),
        "psi_of_size"_a = to_numpy(r.psi_of_size), "alpha"_a = fit.alpha, "alpha_stderr"_a = fit.alpha_stderr,
        "nu"_a = fit.nu, "nu_stderr"_a = fit.nu_stderr, "fit_converged"_a = fit.converged,
        "fit_min_size"_a = r.clusters.n_min, "ks_distance"_a = r.clusters.ks_distance,
        "alpha_bootstrap_stderr"_a = r.clusters.alpha_bootstrap_stderr,
        "nu_bootstrap_stderr"_a = r.clusters.nu_bootstrap_stderr, "xi_c"_a = r.xi_c,
        "multiaxial_fraction"_a = r.multiaxial_fraction, "clusters"_a = r.cluster_count,
        "mean_size"_a = r.mean_cluster_size, "theta_c"_a = f.options.theta_c);
  }
};

constexpr const char* kFrames =
    "positions: (N, d) or (frames, N, d) float64, wrapped or not; velocities: the nonaffine velocities (or AQS\n"
    "displacements), same shape; radii: (N,); box: the side length L, d equal lengths, the (d, d) edge\n"
    "matrix (rows a1 = (L, 0[, 0]), a2 = (delta, L[, 0])[, a3]) or (frames, d, d); offset: the Lees-Edwards\n"
    "offset delta (a number or one per frame; default the edges' a2[0], else 0). Several frames pool as\n"
    "granflow analyze pools a run's frames. Keyword options, with analyze's defaults (lengths follow\n"
    "the radii's d_m = R_S + R_L):\n";

std::string doc(const std::string& head) { return head + "\n\n" + kFrames + analysis_keywords_help(); }

}  // namespace

void bind_analysis(py::module_& m) {
  const auto args = [](const char* name, auto body, const std::string& help, py::module_& module) {
    module.def(
        name,
        [body](py::object positions, py::object velocities, py::object radii, py::object box, py::object offset,
               py::kwargs kwargs) {
          return body(FrameArguments{positions, velocities, radii, box, offset}, kwargs);
        },
        help.c_str(), py::arg("positions"), py::arg("velocities"), py::arg("radii"), py::arg("box"),
        py::arg("offset") = py::none());
  };
  args(
      "spectrum",
      [](const FrameArguments& a, const py::kwargs& k) { return dispatch<SpectrumBody>(a, k, {Part::spectrum}, true); },
      doc("E(k) of the nonaffine field on the Lees-Edwards reciprocal lattice, and its exponent beta.\n"
          "method='fast' (the type-1 NUFFT, default) or 'direct' (the reference sum over particles)."),
      m);
  args(
      "correlation",
      [](const FrameArguments& a, const py::kwargs& k) {
        return dispatch<CorrelationBody>(a, k, {Part::spectrum, Part::correlation}, true);
      },
      doc("The three C(r): C (density-weighted, the seed's), C_pair and C_field (from the spectrum), with\n"
          "their exponential tail fits xi_s, xi_s_pair, xi_s_field."),
      m);
  args(
      "vorticity",
      [](const FrameArguments& a, const py::kwargs& k) {
        return dispatch<VorticityBody>(a, k, {Part::vorticity}, false);
      },
      doc("Coarse-grained density rho, velocity du and vorticity omega at the particles (2D: omega_z),\n"
          "Gaussian kernel of width d_m cut at cg_cut."),
      m);
  args(
      "clusters",
      [](const FrameArguments& a, const py::kwargs& k) { return dispatch<ClusterBody>(a, k, {Part::clusters}, false); },
      doc("Vortex clusters per frame (label per particle, size and polar order psi per cluster) and, over\n"
          "all frames, P(N_C), the cut-off power-law fit (alpha, nu), xi_C and the multiaxial fraction."),
      m);
}

}  // namespace granflow::python
