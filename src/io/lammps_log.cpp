#include "io/lammps_log.hpp"

#include <fmt/format.h>

#include <fstream>
#include <limits>
#include <string_view>

#include "io/xyz.hpp"  // text_io helpers

namespace granflow::io {
namespace {

namespace fs = std::filesystem;

std::ifstream open_text(const fs::path& file, const char* what) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) text_io::fail(file, 0, fmt::format("is a directory, expected {}", what));
  std::ifstream in(file, std::ios::binary);
  if (!in) text_io::fail(file, 0, "cannot open file for reading");
  return in;
}

bool getline_clean(std::istream& in, std::string& s, const fs::path& file) {
  if (!std::getline(in, s)) {
    if (in.bad()) text_io::fail(file, 0, "read error");
    return false;
  }
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return true;
}

std::optional<std::vector<double>> numbers(const std::vector<std::string_view>& tokens) {
  std::vector<double> v;
  v.reserve(tokens.size());
  for (std::string_view t : tokens) {
    const auto x = text_io::parse_real(t);
    if (x) {
      v.push_back(*x);
      continue;
    }
    // LAMMPS prints non-finite thermo values as nan / inf / -nan.
    if (t == "nan" || t == "-nan" || t == "NaN" || t == "inf" || t == "-inf") {
      v.push_back(t[0] == '-' && t != "-nan"                ? -std::numeric_limits<double>::infinity()
                  : t.find("inf") != std::string_view::npos ? std::numeric_limits<double>::infinity()
                                                            : std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    return std::nullopt;
  }
  return v;
}

}  // namespace

int ThermoBlock::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

LammpsLog read_lammps_log(const fs::path& file) {
  std::ifstream in = open_text(file, "a LAMMPS log");
  LammpsLog log;
  std::string s;
  std::size_t number = 0;
  ThermoBlock* block = nullptr;  // the block being read
  while (getline_clean(in, s, file)) {
    ++number;
    const auto tokens = text_io::split_whitespace(s);
    if (block) {
      if (!tokens.empty() && tokens[0].substr(0, 7) == "WARNING") continue;
      const auto row = tokens.size() == block->columns.size() ? numbers(tokens) : std::nullopt;
      if (row) {
        block->rows.push_back(*row);
        block->row_line.push_back(number);
        continue;
      }
      block = nullptr;  // "Loop time of", or the log was cut short
    }
    if (tokens.empty()) continue;
    if (log.version.empty() && s.rfind("LAMMPS (", 0) == 0) {
      const auto close = s.rfind(')');
      log.version = s.substr(8, close == std::string::npos || close < 8 ? std::string::npos : close - 8);
      continue;
    }
    if (tokens[0] == "Step" && tokens.size() >= 2) {
      ThermoBlock b;
      b.header_line = number;
      for (auto t : tokens) b.columns.emplace_back(t);
      log.blocks.push_back(std::move(b));
      block = &log.blocks.back();
      continue;
    }
    if (s.find('$') != std::string::npos) continue;  // echoed before substitution
    const auto word = [&](std::size_t k) { return k < tokens.size() ? std::string(tokens[k]) : std::string(); };
    const auto real = [&](std::size_t k) -> std::optional<double> {
      return k < tokens.size() ? text_io::parse_real(tokens[k]) : std::nullopt;
    };
    if (tokens[0] == "units" && tokens.size() == 2)
      log.units = word(1);
    else if (tokens[0] == "dimension" && tokens.size() == 2) {
      if (const auto d = text_io::parse_integer(tokens[1])) log.dimension = static_cast<int>(*d);
    } else if (tokens[0] == "timestep" && tokens.size() == 2) {
      if (const auto dt = real(1)) log.timestep = *dt;
    } else if (tokens[0] == "thermo_modify") {
      for (std::size_t k = 1; k + 1 < tokens.size(); ++k)
        if (tokens[k] == "norm") log.norm = tokens[k + 1] == "yes";
    } else if (tokens[0] == "fix" && tokens.size() > 4 && tokens[3] == "deform") {
      for (std::size_t k = 5; k + 2 < tokens.size(); ++k)
        if (tokens[k] == "xy" && tokens[k + 1] == "erate")
          if (const auto r = real(k + 2)) {
            log.erate = *r;
            log.erate_line = number;
          }
    }
  }
  if (log.blocks.empty())
    text_io::fail(file, 0,
                  "no thermo output: no header line of thermo columns starting with 'Step' (is it a LAMMPS log?)");
  return log;
}

PrintSeries read_fix_print(const fs::path& file) {
  std::ifstream in = open_text(file, "a fix print series");
  PrintSeries out;
  std::string s;
  std::size_t number = 0;
  while (getline_clean(in, s, file)) {
    ++number;
    const std::string_view text = std::string_view(s).substr(0, s.find('#'));
    const auto tokens = text_io::split_whitespace(text);
    if (tokens.empty()) continue;
    if (tokens.size() != 2)
      text_io::fail(file, number, fmt::format("expected two columns (step and energy), found {}", tokens.size()));
    const auto step = text_io::parse_integer(tokens[0]);
    if (!step) text_io::fail(file, number, fmt::format("step '{}' is not an integer", tokens[0]));
    const auto value = text_io::parse_real(tokens[1]);
    if (!value) text_io::fail(file, number, fmt::format("energy '{}' is not a finite number", tokens[1]));
    out.step.push_back(*step);
    out.value.push_back(*value);
    out.line.push_back(number);
  }
  if (out.step.empty()) text_io::fail(file, 0, "no rows: expected lines of step and energy (fix print)");
  return out;
}

}  // namespace granflow::io
