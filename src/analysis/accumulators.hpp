// The list of analyses: which accumulator each Part (and --keep-fields)
// adds, in the order they run and write.
#pragma once
#include "analysis/accumulator.hpp"

namespace granflow::analysis {

// The accumulators `setup.options` asks for. Throws UsageError for options
// an accumulator refuses.
Accumulators make_accumulators(const AnalysisSetup& setup);

}  // namespace granflow::analysis
