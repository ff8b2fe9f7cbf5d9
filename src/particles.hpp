// Per-property particle arrays in the engine's internal order (re-sorted at
// pair-list builds for locality); tag[i] is particle i's stable identity.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "vec.hpp"

namespace granflow {

template <int D>
struct Particles {
  std::vector<Vec<D>> position;  // wrapped at pair-list builds, continuous between them
  std::vector<Vec<D>> velocity;  // nonaffine (peculiar) velocity du
  std::vector<Vec<D>> force;
  std::vector<double> radius;
  std::vector<std::uint8_t> species;  // 0 = small, 1 = large
  std::vector<std::uint32_t> tag;
  double mass = 1.0;  // equal masses (docs/physics.md section 1)

  std::size_t size() const { return position.size(); }

  void resize(std::size_t n) {
    position.resize(n);
    velocity.resize(n);
    force.resize(n);
    radius.resize(n);
    species.resize(n);
    tag.resize(n);
  }

  // Moves every array's element i to index destination[i], in place: a
  // rebuild allocates no second copy of the arrays (each one's would leave
  // the heap a hole, and the peak RSS grew by them).
  void permute_to(const std::vector<int>& destination) {
    std::vector<bool> moved(destination.size());
    apply(position, destination, moved);
    apply(velocity, destination, moved);
    apply(force, destination, moved);
    apply(radius, destination, moved);
    apply(species, destination, moved);
    apply(tag, destination, moved);
  }

  // Bytes held by the arrays (capacity), for memory accounting.
  std::size_t memory_bytes() const {
    return bytes(position) + bytes(velocity) + bytes(force) + bytes(radius) + bytes(species) + bytes(tag);
  }

  // index_of_tag[t] = internal index of the particle with tag t.
  std::vector<std::uint32_t> index_of_tag() const {
    std::vector<std::uint32_t> idx(size());
    for (std::size_t i = 0; i < size(); ++i) idx[tag[i]] = static_cast<std::uint32_t>(i);
    return idx;
  }

 private:
  template <class T>
  static std::size_t bytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
  }

  // Follows each cycle of the permutation: the value carried from the
  // cycle's start goes to its destination, and that slot's old value on.
  template <class T>
  static void apply(std::vector<T>& v, const std::vector<int>& destination, std::vector<bool>& moved) {
    std::fill(moved.begin(), moved.end(), false);
    for (std::size_t start = 0; start < destination.size(); ++start) {
      if (moved[start]) continue;
      moved[start] = true;
      T carried = v[start];
      for (std::size_t to = std::size_t(destination[start]); to != start; to = std::size_t(destination[to])) {
        std::swap(carried, v[to]);
        moved[to] = true;
      }
      v[start] = carried;
    }
  }
};

// Positions in tag order.
template <int D>
std::vector<Vec<D>> positions_by_tag(const Particles<D>& p) {
  std::vector<Vec<D>> r(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) r[p.tag[i]] = p.position[i];
  return r;
}

template <int D>
double max_radius(const Particles<D>& p) {
  double r = 0;
  for (double x : p.radius) r = std::max(r, x);
  return r;
}

// Index of the first particle with a non-finite position, velocity or
// force, if any.
template <int D>
std::optional<std::size_t> first_non_finite(const Particles<D>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < D; ++a)
      if (!std::isfinite(p.position[i][a]) || !std::isfinite(p.velocity[i][a]) || !std::isfinite(p.force[i][a]))
        return i;
  return std::nullopt;
}

}  // namespace granflow
