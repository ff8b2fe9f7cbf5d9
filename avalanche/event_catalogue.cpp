#include "avalanche/event_catalogue.hpp"

#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "io/h5.hpp"

namespace granflow::avalanche {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct DoubleColumn {
  const char* name;
  std::vector<double> EventCatalogue::*member;
  const char* unit;
  bool required;  // present in every AQS events group
};
struct IntColumn {
  const char* name;
  std::vector<std::int64_t> EventCatalogue::*member;
  const char* unit;
  bool required;
};

// One table drives writing, reading and the consistency check.
constexpr DoubleColumn kDoubles[] = {
    {"strain", &EventCatalogue::strain, "1", true},
    {"energy_drop", &EventCatalogue::energy_drop, "k_s (2 R_S)^2", true},
    {"stress_drop", &EventCatalogue::stress_drop, "k_s / (2 R_S)^(d-2)", true},
    {"duration", &EventCatalogue::duration, "sqrt(m / k_s)", false},
    {"strain_span", &EventCatalogue::strain_span, "1", false},
    {"participation_ratio", &EventCatalogue::participation_ratio, "1", true},
    {"radius_of_gyration", &EventCatalogue::radius_of_gyration, "2 R_S", true},
};
constexpr IntColumn kInts[] = {
    {"step", &EventCatalogue::step, "step", true},
    {"moved_particles", &EventCatalogue::moved_particles, "particles", true},
};

}  // namespace

void EventCatalogue::check_consistent() const {
  const std::size_t n = size();
  for (const auto& c : kDoubles)
    if ((this->*c.member).size() != n)
      throw std::invalid_argument(fmt::format("event catalogue: column {} has {} entries, energy_drop {}", c.name,
                                              (this->*c.member).size(), n));
  for (const auto& c : kInts)
    if ((this->*c.member).size() != n)
      throw std::invalid_argument(fmt::format("event catalogue: column {} has {} entries, energy_drop {}", c.name,
                                              (this->*c.member).size(), n));
}

void EventCatalogue::push_from(const EventCatalogue& other, std::size_t i) {
  for (const auto& c : kDoubles) (this->*c.member).push_back((other.*c.member).at(i));
  for (const auto& c : kInts) (this->*c.member).push_back((other.*c.member).at(i));
}

void write_catalogue(hid_t loc, const std::string& path, const EventCatalogue& events) {
  events.check_consistent();
  const io::h5::Group group = io::h5::create_group(loc, path);
  const hsize_t n = events.size();
  io::h5::write_attribute(group, "events", static_cast<std::int64_t>(n));
  for (const auto& c : kInts) {
    io::h5::write_dataset(group, c.name, {n}, events.*c.member);
    io::h5::write_attribute(io::h5::open_dataset(group, c.name), "unit", std::string(c.unit));
  }
  for (const auto& c : kDoubles) {
    io::h5::write_dataset(group, c.name, {n}, events.*c.member);
    io::h5::write_attribute(io::h5::open_dataset(group, c.name), "unit", std::string(c.unit));
  }
}

EventCatalogue read_catalogue(hid_t loc, const std::string& path) {
  if (!io::h5::exists(loc, path)) throw io::IoError(fmt::format("'{}' has no {}", io::h5::file_name(loc), path));
  const io::h5::Group group = io::h5::open_group(loc, path);
  EventCatalogue events;
  auto column_length = [&](const char* name) -> std::optional<hsize_t> {
    if (!io::h5::exists(group, name)) return std::nullopt;
    const auto dims = io::h5::shape(io::h5::open_dataset(group, name));
    if (dims.size() != 1)
      throw io::IoError(fmt::format("'{}': {}/{} is not one-dimensional", io::h5::file_name(loc), path, name));
    return dims[0];
  };
  const auto n_opt = column_length("energy_drop");
  if (!n_opt) throw io::IoError(fmt::format("'{}' has no {}/energy_drop", io::h5::file_name(loc), path));
  const hsize_t n = *n_opt;
  auto check_length = [&](const char* name, bool required) {
    const auto len = column_length(name);
    if (!len) {
      if (required) throw io::IoError(fmt::format("'{}' has no {}/{}", io::h5::file_name(loc), path, name));
      return false;
    }
    if (*len != n)
      throw io::IoError(fmt::format("'{}': {}/{} has {} entries, {}/energy_drop has {}", io::h5::file_name(loc), path,
                                    name, *len, path, n));
    return true;
  };
  for (const auto& c : kDoubles)
    events.*c.member =
        check_length(c.name, c.required) ? io::h5::read_all<double>(group, c.name) : std::vector<double>(n, kNaN);
  for (const auto& c : kInts)
    events.*c.member = check_length(c.name, c.required) ? io::h5::read_all<std::int64_t>(group, c.name)
                                                        : std::vector<std::int64_t>(n, -1);
  return events;
}

}  // namespace granflow::avalanche
