#include "avalanche/size_samples.hpp"

#include <algorithm>
#include <cmath>

#include "avalanche/units.hpp"

namespace granflow::avalanche {

bool same_length(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(a, b); }

std::vector<SizeRuns> size_samples(const std::vector<RunEvents>& runs, const CatalogueOf& catalogue,
                                   std::size_t blocks) {
  std::vector<SizeRuns> out;
  double last = 0;
  for (const RunEvents& r : runs) {
    if (out.empty() || !same_length(last, r.box_length)) {
      out.push_back(SizeRuns{Units{r.mean_diameter}.length(r.box_length), {}, {}, {}});
      last = r.box_length;
    }
    const EventCatalogue events = catalogue(r);
    std::vector<double> sizes;
    for (double e : events.energy_drop) sizes.push_back(Units{r.mean_diameter}.energy(e));
    out.back().runs.push_back(std::move(sizes));
    out.back().block.push_back(strain_blocks(events.strain, r.strain_start, r.strain_end, blocks));
    out.back().blocks.push_back(blocks);
  }
  return out;
}

std::vector<SizeRuns> with_events(const std::vector<SizeRuns>& sizes) {
  std::vector<SizeRuns> out;
  for (const SizeRuns& s : sizes) {
    std::size_t n = 0;
    for (const auto& run : s.runs) n += run.size();
    if (n > 0) out.push_back(s);
  }
  return out;
}

}  // namespace granflow::avalanche
