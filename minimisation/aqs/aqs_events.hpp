// What an AQS event did, from its nonaffine displacement field du (tag
// order): how many particles moved more than a threshold, the participation
// ratio PR = (sum |du|^2)^2 / (N sum |du|^4) (1 for a uniform field, 1/N for
// one particle) and the radius of gyration of |du|^2 about its centre
// (periodic: positions are taken as minimum images from the particle that
// moved most).
#pragma once
#include <cstdint>
#include <vector>

#include "box.hpp"

namespace granflow::aqs {

struct EventMeasures {
  std::int64_t moved_particles = 0;
  double participation_ratio = 0;
  double radius_of_gyration = 0;
};

template <int D>
EventMeasures measure_event(const std::vector<Vec<D>>& du, const std::vector<Vec<D>>& position, const Box<D>& box,
                            double moved_threshold) {
  EventMeasures m;
  double s2 = 0, s4 = 0;
  std::size_t peak = 0;
  for (std::size_t i = 0; i < du.size(); ++i) {
    const double w = norm2(du[i]);
    s2 += w;
    s4 += w * w;
    if (w > norm2(du[peak])) peak = i;
    m.moved_particles += w > moved_threshold * moved_threshold;
  }
  if (!(s2 > 0)) return m;
  m.participation_ratio = s2 * s2 / (double(du.size()) * s4);
  Vec<D> centre{};
  std::vector<Vec<D>> rel(du.size());
  for (std::size_t i = 0; i < du.size(); ++i) {
    rel[i] = box.minimum_image(position[i] - position[peak]);
    centre += rel[i] * norm2(du[i]);
  }
  centre *= 1.0 / s2;
  double rg2 = 0;
  for (std::size_t i = 0; i < du.size(); ++i) rg2 += norm2(rel[i] - centre) * norm2(du[i]);
  m.radius_of_gyration = std::sqrt(rg2 / s2);
  return m;
}

}  // namespace granflow::aqs
