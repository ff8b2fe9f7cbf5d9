#include "analysis/accumulators.hpp"

#include <functional>
#include <utility>

#include "analysis/cluster_accumulator.hpp"
#include "analysis/correlation_accumulator.hpp"
#include "analysis/kept_fields.hpp"
#include "analysis/pdf_accumulator.hpp"
#include "analysis/spectrum_accumulator.hpp"
#include "analysis/vorticity_accumulator.hpp"

namespace granflow::analysis {

namespace {

template <class T>
std::unique_ptr<Accumulator> make(const AnalysisSetup& s) {
  return std::make_unique<T>(s);
}

using Maker = std::unique_ptr<Accumulator> (*)(const AnalysisSetup&);

// One line per analysis. Order matters: an accumulator reads the results of
// those before it (the correlation the spectrum's, the vorticity the PDFs').
const std::pair<Part, Maker> kList[] = {
    {Part::spectrum, make<SpectrumAccumulator>}, {Part::correlation, make<CorrelationAccumulator>},
    {Part::pdf, make<PdfAccumulator>},           {Part::vorticity, make<VorticityAccumulator>},
    {Part::clusters, make<ClusterAccumulator>},
};

}  // namespace

Accumulators make_accumulators(const AnalysisSetup& setup) {
  Accumulators list;
  for (const auto& [part, maker] : kList)
    if (setup.options.wants(part)) list.push_back(maker(setup));
  if (setup.options.keep_fields) list.push_back(make<KeptFieldsAccumulator>(setup));
  return list;
}

}  // namespace granflow::analysis
