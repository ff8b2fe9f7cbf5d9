#include "cli/analyze_table.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace granflow::cli {

SnapshotProgressLine::SnapshotProgressLine(bool quiet) : quiet_(quiet), tty_(isatty(2) != 0) {}

void SnapshotProgressLine::update(std::size_t done, std::size_t total, const std::string& where) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (!tty_ && done < total && std::chrono::duration<double>(now - last_).count() < 5.0) return;
  last_ = now;
  const std::string text = fmt::format("analyze: snapshot {}/{} ({})  {:.1f} s", done, total, where, elapsed);
  if (tty_)
    std::fprintf(stderr, "\r%-100s%s", text.c_str(), done == total ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

namespace {

std::string value_text(double v, double err) {
  if (!std::isfinite(v)) return "n/a";
  return std::isfinite(err) ? fmt::format("{:.4g} +- {:.2g}", v, err) : fmt::format("{:.4g}", v);
}

}  // namespace

void print_analysis_table(const analysis::Pipeline& p, double seconds) {
  const auto& s = p.setup();
  fmt::print("granflow analyze: {} snapshot(s), d = {}, N = {}, L = {:.6g} ({:.2f} s)\n", p.records().size(),
             s.dimension, s.particles, s.box_length, seconds);
  const double n = double(std::max<std::size_t>(p.records().size(), 1));
  fmt::print("  seconds per snapshot: spectrum {:.3f}, correlation {:.3f}, vorticity {:.3f}, clusters {:.3f}\n",
             p.seconds("spectrum") / n, p.seconds("correlation") / n, p.seconds("vorticity") / n,
             p.seconds("clusters") / n);
  fmt::print("  {:<34} {}\n", "quantity", "value");
  for (const auto& a : p.accumulators())
    for (const analysis::TableRow& row : a->table())
      fmt::print("  {:<34} {}\n", row.quantity, value_text(row.value, row.error));
}

}  // namespace granflow::cli
