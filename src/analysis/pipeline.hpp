// The analysis of many snapshots: the list of accumulators the options ask
// for (accumulators.hpp), each snapshot handed to every one of them with the
// coarse-grained fields and clusters computed once, the snapshots of several
// runs pooled exactly (merge), and the results computed at the end (finish).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "analysis/accumulator.hpp"

namespace granflow::analysis {

struct SnapshotRecord {
  int input = 0;  // index of the input file
  std::int64_t frame = 0, step = 0;
  double strain = 0, offset = 0;
};

class Pipeline {
 public:
  // Checks the options against the box (UsageError naming the option).
  Pipeline(const AnalysisOptions& options, int dimension, double box_length, std::int64_t particles,
           double mean_diameter = kMeanDiameter);

  // Adds one snapshot (d must be the dimension given above).
  template <int D>
  void add(const Snapshot<D>& s, const SnapshotRecord& record);

  // Pools another pipeline of the same box and options (snapshots appended).
  void merge(const Pipeline& other);

  // Computes every accumulator's results, in list order.
  void finish();

  const AnalysisSetup& setup() const { return setup_; }
  const AnalysisOptions& options() const { return setup_.options; }
  const std::vector<SnapshotRecord>& records() const { return records_; }
  const Accumulators& accumulators() const { return list_; }
  template <class T>
  const T* find() const {
    return find_accumulator<T>(list_);
  }
  // Seconds spent in one timing (spectrum, correlation, vorticity, clusters, pdf).
  double seconds(const std::string& timing) const;

 private:
  AnalysisSetup setup_;
  Accumulators list_;
  bool need_fields_ = false, need_clusters_ = false;  // what some accumulator of list_ reads
  std::vector<SnapshotRecord> records_;
  std::map<std::string, double> seconds_;
};

}  // namespace granflow::analysis
