// One analysis of many snapshots (freud's compute classes): it adds each
// snapshot's raw sums, merges another accumulator of the same analysis
// (snapshots of several runs pool exactly), computes its results from the
// pooled sums once, and writes its own output group, summary keys and table
// rows. Adding an analysis: one class like these, one line in
// accumulators.cpp (docs/architecture.md).
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/clusters.hpp"
#include "analysis/coarse_grain.hpp"
#include "analysis/options.hpp"
#include "analysis/snapshot.hpp"

namespace granflow::analysis {

// What every accumulator of one pipeline shares: the box and the options,
// checked against it (Pipeline).
struct AnalysisSetup {
  AnalysisOptions options;
  int dimension = 3;
  double box_length = 0;
  std::int64_t particles = 0;
  double mean_diameter = kMeanDiameter;
  int shells = 0;    // spectrum shells up to max(k_max, fit_k_max)
  double r_max = 0;  // range of C(r)
};

// One snapshot and what the pipeline derived from it once for all
// accumulators: coarse-grained fields and vortex clusters, when any needs them.
template <int D>
struct SnapshotView {
  const Snapshot<D>& snapshot;
  const CoarseFields<D>* fields;  // null unless some accumulator needs_fields()
  const Clusters* clusters;       // null unless some accumulator needs_clusters()
};

// A line of the printed table: value +- error (NaN error: none).
struct TableRow {
  std::string quantity;
  double value, error;
};

class Accumulator;
using Accumulators = std::vector<std::unique_ptr<Accumulator>>;

class Accumulator {
 public:
  virtual ~Accumulator() = default;

  virtual bool needs_fields() const { return false; }
  virtual bool needs_clusters() const { return false; }
  virtual void add(const SnapshotView<2>& s) = 0;
  virtual void add(const SnapshotView<3>& s) = 0;
  // `other` is an accumulator of the same class and setup.
  virtual void merge(const Accumulator& other) = 0;
  // Results from the pooled sums; `earlier` are the accumulators before this
  // one in the list, finished (the correlation reads the spectrum's).
  virtual void finish(const Accumulators& earlier) = 0;
  virtual void write(hid_t analysis_group) const = 0;
  virtual void summarise(nlohmann::json& summary) const = 0;
  virtual std::vector<TableRow> table() const { return {}; }
  // Which timing of the summary (seconds_<name>) its add() time goes to; empty: none.
  virtual std::string timing_name() const = 0;
};

// The accumulator of class T in `list`, or null.
template <class T>
const T* find_accumulator(const Accumulators& list) {
  for (const auto& a : list)
    if (const T* t = dynamic_cast<const T*>(a.get())) return t;
  return nullptr;
}

// Implements add() for both dimensions with T's template add_snapshot<D>
// and merge() with T's merge_from(const T&).
template <class T>
class AccumulatorOf : public Accumulator {
 public:
  void add(const SnapshotView<2>& s) override { static_cast<T*>(this)->add_snapshot(s); }
  void add(const SnapshotView<3>& s) override { static_cast<T*>(this)->add_snapshot(s); }
  void merge(const Accumulator& other) override { static_cast<T*>(this)->merge_from(dynamic_cast<const T&>(other)); }
};

// Writes a 1-D dataset of doubles.
void write_vector(hid_t group, const std::string& name, const std::vector<double>& v);

// NaN -> JSON null.
nlohmann::json json_number(double v);

}  // namespace granflow::analysis
