// Cell list + half pair list for the Lees-Edwards box, with the co-moving
// rebuild test of docs/physics.md section 3.
//
// Cells are slabs in fractional coordinates of the sheared lattice, sized
// from the face distances, so the plain 3^d stencil (with periodic wrap in
// lattice coordinates) is complete for any offset: no special case at the
// shear boundary. Each pair is stored once (i < j) with the lattice image of
// j it uses; between builds positions are not wrapped and the offset is kept
// continuous, so a stored image stays the right one.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "box.hpp"
#include "errors.hpp"
#include "particles.hpp"
#include "pair_candidates.hpp"
#include "pair_kernel_types.hpp"

namespace granflow {

// Sets v's size when its values need not be kept. Past the capacity it
// frees the old buffer first and takes the size plus an eighth: resize()
// would copy the old values into a new buffer beside them and double the
// capacity, and that copy was the peak RSS of the first rebuild (about 17
// bytes per particle at N = 65536).
template <class T>
void resize_discarding(std::vector<T>& v, std::size_t size) {
  if (size > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(size + size / 8);
  }
  v.resize(size);
}

// |d|^2 of the displacement of a particle now at r from its place at the
// list's build, b, less the affine flow of the strain since then.
template <int D>
inline double nonaffine_displacement2(const Vec<D>& r, const Vec<D>& b, double strain_since_build) {
  Vec<D> d = r - b;
  d[0] -= strain_since_build * b[1];
  return norm2(d);
}

// Image of a stored pair, packed with the partner index: low bits j, high
// bits the image code, 2 bits per dimension holding n_a + 1 (so the force
// loop decodes it with shifts, no table).
struct PairEntry {
  static constexpr int kCodeShift = 26;
  static constexpr std::uint32_t kIndexMask = (1u << kCodeShift) - 1;
  static std::uint32_t pack(std::uint32_t j, int code) { return j | (std::uint32_t(code) << kCodeShift); }
  static std::uint32_t index(std::uint32_t e) { return e & kIndexMask; }
  static int code(std::uint32_t e) { return int(e >> kCodeShift); }
  // n_a of the image code.
  static int image(int code, int a) { return ((code >> (2 * a)) & 3) - 1; }
};

// Number of image codes (table size; only 3^d of them occur).
template <int D>
constexpr int kImageCodes = 1 << (2 * D);

// The 3^d neighbour offsets of the cell stencil.
template <int D>
constexpr int kStencilSize = D == 3 ? 27 : 9;

template <int D>
inline int image_code(const Image<D>& n) {
  int code = 0;
  for (int a = 0; a < D; ++a) code |= (n[a] + 1) << (2 * a);
  return code;
}

template <int D>
inline Image<D> image_of_code(int code) {
  Image<D> n;
  for (int a = 0; a < D; ++a) n[a] = PairEntry::image(code, a);
  return n;
}

// Lattice shift of every image code for the box's current offset.
template <int D>
inline std::array<Vec<D>, kImageCodes<D>> image_shift_table(const Box<D>& box) {
  std::array<Vec<D>, kImageCodes<D>> shift;
  for (int code = 0; code < kImageCodes<D>; ++code) shift[code] = box.shift(image_of_code<D>(code));
  return shift;
}

template <int D>
inline Image<D> stencil_offset(int k) {
  Image<D> n;
  for (int a = 0; a < D; ++a) {
    n[a] = k % 3 - 1;
    k /= 3;
  }
  return n;
}

template <int D>
class PairList {
 public:
  // max_contact_distance: the largest R_i + R_j in the system.
  PairList(double skin, double max_contact_distance) : skin_(skin), max_contact_(max_contact_distance) {}

  double skin() const { return skin_; }
  double list_cutoff() const { return max_contact_ + skin_; }

  // Start of a new list: folds the offset, wraps positions into the primary
  // cell, sorts particles by cell (locality) and builds the pair list.
  void rebuild(Particles<D>& p, Box<D>& box, double strain) {
    box.offset = box.wrapped_offset();
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int m = 0; m < D; ++m)  // before the wrap, which would put a NaN on a face
        if (!std::isfinite(p.position[i][m]))
          throw NonFiniteError("particle " + std::to_string(p.tag[i]) + " (tag) has a non-finite position");
      p.position[i] = box.wrap(p.position[i]);
      const Vec<D> s = box.fractional(p.position[i]);
      for (int m = 0; m < D; ++m)  // false for NaN too
        if (!(s[m] >= 0.0 && s[m] < 1.0))
          throw NonFiniteError("particle " + std::to_string(p.tag[i]) + " (tag) has a non-finite or runaway position");
    }
    assign_cells(p, box);
    destinations_by_cell();
    p.permute_to(cell_of_);
    build(p, box, strain);  // its cell indices overwrite the destinations
  }

  // Builds the list from the positions as they are (no wrap, no sort): also
  // how a checkpoint restores the list it was written with. Positions must
  // lie in the primary cell (fractional coordinates in [0, 1)).
  void build(const Particles<D>& p, const Box<D>& box, double strain) {
    for (const auto& r : p.position) {
      const Vec<D> s = box.fractional(r);
      for (int m = 0; m < D; ++m)
        if (!(s[m] >= 0.0 && s[m] < 1.0))
          throw std::invalid_argument("PairList::build: a position lies outside the primary cell (wrap it first)");
    }
    build_position_ = p.position;
    build_offset_ = box.offset;
    build_strain_ = strain;
    assign_cells(p, box);
    fill_pairs(p, box);
    fill_long_pairs();
    reverse_ready_ = false;
    if (reverse_wanted_) fill_reverse(p.size());
    std::vector<int>().swap(cell_of_);  // a build's alone: not held between builds
    ++builds_;
  }

  // Restores the build state of a checkpoint and rebuilds the same list.
  void restore(const Particles<D>& p, const std::vector<Vec<D>>& build_position, double build_offset,
               double build_strain, const Box<D>& box) {
    Particles<D> at_build = p;
    at_build.position = build_position;
    Box<D> b = box;
    b.offset = build_offset;
    build(at_build, b, build_strain);
  }

  // The list stays valid while 2 max|d_i| + |Gamma| (r_cut + s) <= s, with
  // d_i the displacement relative to the affine flow since the build.
  bool needs_rebuild(const Particles<D>& p, double strain) const {
    const std::int64_t n = std::int64_t(p.size());
    double max_d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
    for (std::int64_t i = 0; i < n; ++i) max_d2 = std::max(max_d2, nonaffine_displacement2(i, p.position[i], strain));
    return needs_rebuild_given(max_d2, strain);
  }

  // |d_i|^2 of particle i at position r and total strain `strain`.
  double nonaffine_displacement2(std::int64_t i, const Vec<D>& r, double strain) const {
    return granflow::nonaffine_displacement2(r, build_position_[i], strain - build_strain_);
  }

  // The same test for a max |d_i|^2 the caller computed (the MD step does it
  // inside its position update, saving a pass over the particles).
  bool needs_rebuild_given(double max_d2, double strain) const {
    const double budget = skin_ - std::abs(strain - build_strain_) * list_cutoff();
    return budget <= 0 || max_d2 > 0.25 * budget * budget;
  }

  std::size_t pair_count() const { return entry_.size(); }

  // Bytes held by the cell list, the pair list and the force work arrays.
  std::size_t memory_bytes() const {
    const auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return b(cell_of_) + b(cell_start_) + b(cell_members_) + b(start_) + b(entry_) + b(first_offset_) + b(long_pairs_) +
           b(reverse_start_) + b(reverse_pair_) + b(build_position_) + b(scratch_.particles) + b(scratch_.positions) +
           b(scratch_.pair_force);
  }
  std::int64_t builds() const { return builds_; }
  // How far past particle i, in sorted index, the partners of i typically
  // reach: the particles of one layer of cells (a row in 2D) and one cell,
  // at the mean density. The force pass prefetches that far ahead.
  std::int64_t forward_reach() const {
    double cells = 1, reach = 1;
    for (int m = 0; m < D; ++m) cells *= ncell_[m];
    for (int m = 0; m < D - 1; ++m) reach *= ncell_[m];
    if constexpr (D == 3) reach += ncell_[0];
    return std::int64_t((reach + 1) * double(build_position_.size()) / cells);
  }
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& entries() const { return entry_; }
  // first_offsets()[q]: the first member i of stored pair q less the first
  // particle of its block of kSumParticles (the force pass works by block):
  // one byte a pair where the member itself would take four.
  const std::vector<std::uint8_t>& first_offsets() const { return first_offset_; }

  // The stored pairs (i, j) with j - i >= long_reach(), by partner j and
  // then i (pairs through the periodic wrap of the slowest cell axis): with
  // them, the pairs reaching from below into particles [lo, hi) are these
  // and those of particles [lo - long_reach(), lo), without a reverse list.
  struct LongPair {
    std::uint32_t partner, first, entry;
  };
  const std::vector<LongPair>& long_pairs() const { return long_pairs_; }
  std::int64_t long_reach() const { return long_reach_; }

  // The pairs in which particle j is the second member, as indices into
  // entries() (the velocity-free laws' gather needs them). Built on the
  // first call and then at every build; MD lists never hold them.
  void build_reverse() {
    reverse_wanted_ = true;
    if (!reverse_ready_) fill_reverse(start_.empty() ? 0 : start_.size() - 1);
  }
  bool has_reverse() const { return reverse_ready_; }
  const std::vector<std::uint32_t>& reverse_start() const { return require_reverse(reverse_start_); }
  const std::vector<std::uint32_t>& reverse_pairs() const { return require_reverse(reverse_pair_); }
  // Work arrays of the force evaluation, sized with the list.
  ForceScratch& force_scratch() { return scratch_; }

  const std::vector<Vec<D>>& build_position() const { return build_position_; }
  double build_offset() const { return build_offset_; }
  double build_strain() const { return build_strain_; }
  const Image<D>& cells() const { return ncell_; }

 private:
  void assign_cells(const Particles<D>& p, const Box<D>& b) {
    if (p.size() > PairEntry::kIndexMask) throw std::runtime_error("too many particles for the pair list");
    for (int m = 0; m < D; ++m) {
      ncell_[m] = int(b.face_distance(m) / list_cutoff());
      if (ncell_[m] < 1)
        throw std::runtime_error("box too small for the pair-list cut-off: L = " + std::to_string(b.L) +
                                 ", cut-off + skin = " + std::to_string(list_cutoff()));
    }
    cell_of_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec<D> s = b.fractional(p.position[i]);
      int c = 0, scale = 1;
      for (int m = 0; m < D; ++m) {
        // s is in [0, 1); the product can round up to ncell_ at the upper face.
        const int k = std::clamp(int(std::floor(s[m] * ncell_[m])), 0, ncell_[m] - 1);
        c += k * scale;
        scale *= ncell_[m];
      }
      cell_of_[i] = c;
    }
  }

  int cell_count() const {
    int n = 1;
    for (int m = 0; m < D; ++m) n *= ncell_[m];
    return n;
  }

  // Stable counting sort of the particles by cell index (row-major cells:
  // x-neighbours are adjacent in memory): cell_of_[i] becomes particle i's
  // index in that order (in place: the rebuild holds no second array). A
  // Z-order curve over the cells measured slower here (bench/RESULTS.md).
  void destinations_by_cell() {
    const int nc = cell_count();
    std::vector<std::uint32_t> next(nc + 1, 0);
    for (int c : cell_of_) ++next[c + 1];
    for (int c = 0; c < nc; ++c) next[c + 1] += next[c];
    for (int& c : cell_of_) c = int(next[c]++);
  }

  // Cell c's members are cell_start_[c] .. cell_start_[c+1] - 1 of
  // cell_members_, or, when the particles are sorted by cell (after a
  // rebuild's sort: contiguous_), those particle indices themselves, and
  // cell_members_ is not held.
  void index_cells() {
    const int nc = cell_count();
    cell_start_.assign(nc + 1, 0);
    for (int c : cell_of_) ++cell_start_[c + 1];
    for (int c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
    contiguous_ = std::is_sorted(cell_of_.begin(), cell_of_.end());
    if (contiguous_) {
      std::vector<std::uint32_t>().swap(cell_members_);
      return;
    }
    cell_members_.resize(cell_of_.size());
    std::vector<std::uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < cell_of_.size(); ++i) cell_members_[next[cell_of_[i]]++] = std::uint32_t(i);
  }

  // Neighbour cells of cell coordinate k with the lattice image each one is
  // seen through.
  void stencil(const Image<D>& k, std::vector<std::pair<int, int>>& out) const {
    out.clear();
    for (int k_off = 0; k_off < kStencilSize<D>; ++k_off) {
      const Image<D> off = stencil_offset<D>(k_off);
      Image<D> n{};
      int c = 0, scale = 1;
      for (int m = 0; m < D; ++m) {
        int q = k[m] + off[m];
        n[m] = q < 0 ? -1 : (q >= ncell_[m] ? 1 : 0);
        q -= n[m] * ncell_[m];
        c += q * scale;
        scale *= ncell_[m];
      }
      out.emplace_back(c, image_code<D>(n));
    }
  }

  // The stencil's cells as runs of members: with particles sorted by cell,
  // cells next to each other in the stencil's order (the x neighbours of a
  // row) whose members follow each other and that share an image make one
  // run, so the candidate loop sees the row at once. The candidates, and
  // so the pairs, come in the same order as cell by cell.
  void stencil_runs(const std::vector<std::pair<int, int>>& cells, std::vector<CandidateRun>& runs) const {
    runs.clear();
    for (auto [cell, code] : cells) {
      const std::uint32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
      if (contiguous_ && !runs.empty() && runs.back().end == begin && runs.back().code == code) {
        runs.back().end = end;
        continue;
      }
      runs.push_back({begin, end, code});
    }
  }

  // The list's arrays keep their capacity from build to build, and a build
  // allocates nothing once they are large enough: each allocation of a
  // build left the heap a hole the next one could not reuse, and the peak
  // RSS grew by them. Each thread finds its pairs into entry_ itself, from
  // an offset at the old list's density plus 5%, and the parts then move
  // down into place; a thread whose part outgrows its room goes on in a
  // vector of its own.
  void fill_pairs(const Particles<D>& p, const Box<D>& box) {
    index_cells();
    const std::int64_t n = std::int64_t(p.size());
    const double skin = skin_;
    const auto shift = image_shift_table(box);
    const int nthreads = omp_get_max_threads();
    const double per_particle = n > 0 ? 1.05 * double(entry_.size()) / double(n) : 0.0;
    const auto room_start = [&](std::int64_t i) { return std::size_t(per_particle * double(i)); };
    if (entry_.size() < room_start(n)) resize_discarding(entry_, room_start(n));
    std::vector<std::vector<std::uint32_t>> spilled(nthreads);
    std::vector<std::uint8_t> in_room(nthreads, 1);
    start_.assign(n + 1, 0);  // each particle's pair count at i + 1 first
    std::vector<std::pair<std::int64_t, std::int64_t>> range(nthreads, {0, 0});
    // Each thread takes one contiguous range of i; concatenating the ranges
    // in order gives the same list for any thread count.
#pragma omp parallel num_threads(nthreads)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      const std::int64_t lo = n * t / nt, hi = n * (t + 1) / nt;
      range[t] = {lo, hi};
      std::vector<std::pair<int, int>> cells;
      std::vector<CandidateRun> runs;
      int cells_of = -1;  // the cell whose stencil `runs` holds (sorted particles share it)
      std::uint32_t* out = entry_.data() + room_start(lo);
      std::size_t room = room_start(hi) - room_start(lo), len = 0;
      for (std::int64_t i = lo; i < hi; ++i) {
        if (cell_of_[i] != cells_of) {
          cells_of = cell_of_[i];
          Image<D> k;
          int c = cells_of;
          for (int m = 0; m < D; ++m) {
            k[m] = c % ncell_[m];
            c /= ncell_[m];
          }
          stencil(k, cells);
          stencil_runs(cells, runs);
        }
        const Vec<D> ri = p.position[i];
        const double reach_i = p.radius[i] + skin;
        const std::size_t before = len;
        for (const CandidateRun& run : runs) {
          std::uint32_t q = run.begin;
          // When the runs are of consecutive particle indices, only the
          // part of a run after i can hold partners j > i.
          if (contiguous_ && q < run.end) {
            const std::int64_t skip = i + 1 - std::int64_t(q);
            q += std::uint32_t(std::clamp<std::int64_t>(skip, 0, run.end - q));
          }
          if (room < len + (run.end - q)) {  // out of room: on in a vector of the thread's own
            auto& own = spilled[t];
            if (in_room[t]) own.assign(out, out + len);
            in_room[t] = 0;
            own.resize(len + len / 4 + (run.end - q) + 64);
            out = own.data();
            room = own.size();
          }
          const Vec<D>& s = shift[run.code];
          const std::uint32_t code = PairEntry::pack(0, run.code);
          if (contiguous_)
            len = append_candidates<D>(p.position.data(), p.radius.data(), std::uint32_t(i), ri, reach_i, s, code, q,
                                       run.end, out, len);
          else
            len = append_candidates_scalar<D>(p.position.data(), p.radius.data(), std::uint32_t(i), ri, reach_i, s,
                                              code, q, run.end, out, len, cell_members_.data());
        }
        start_[i + 1] = std::uint32_t(len - before);
      }
    }
    for (std::int64_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
    // With every part in its room, each one's place is at or below its room
    // (the rooms before it hold at least the pairs before it), so moving
    // them down in thread order overwrites nothing unread. Otherwise the
    // parts still in their rooms are set aside first.
    const bool all_in_room = std::all_of(in_room.begin(), in_room.end(), [](std::uint8_t r) { return r != 0; });
    for (int t = 0; t < nthreads && !all_in_room; ++t) {
      const auto [lo, hi] = range[t];
      if (in_room[t])
        spilled[t].assign(entry_.begin() + room_start(lo), entry_.begin() + room_start(lo) + count_of(lo, hi));
    }
    if (entry_.size() < start_[n]) resize_discarding(entry_, start_[n]);
    for (int t = 0; t < nthreads; ++t) {
      const auto [lo, hi] = range[t];
      const std::uint32_t* part = all_in_room ? entry_.data() + room_start(lo) : spilled[t].data();
      if (part != entry_.data() + start_[lo]) std::copy(part, part + count_of(lo, hi), entry_.begin() + start_[lo]);
    }
    entry_.resize(start_[n]);
    resize_discarding(first_offset_, start_[n]);
    static_assert(kSumParticles <= 256, "a first member's offset in its block must fit a byte");
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
      std::fill(first_offset_.begin() + start_[i], first_offset_.begin() + start_[i + 1],
                std::uint8_t(i % kSumParticles));
    scratch_.resize(n);
  }

  std::uint32_t count_of(std::int64_t lo, std::int64_t hi) const { return start_[hi] - start_[lo]; }

  // Two layers of cells past each particle's: farther pairs are few (the
  // wrap of the slowest axis) and go to the long list.
  void fill_long_pairs() {
    long_reach_ = std::max<std::int64_t>(1, 2 * forward_reach());
    long_pairs_.clear();
    const std::int64_t n = std::int64_t(start_.size()) - 1;
    for (std::int64_t i = 0; i < n; ++i)
      for (std::uint32_t q = start_[i]; q < start_[i + 1]; ++q) {
        const std::uint32_t j = PairEntry::index(entry_[q]);
        if (std::int64_t(j) - i >= long_reach_) long_pairs_.push_back({j, std::uint32_t(i), entry_[q]});
      }
    std::sort(long_pairs_.begin(), long_pairs_.end(), [](const LongPair& a, const LongPair& b) {
      return a.partner != b.partner ? a.partner < b.partner : a.first < b.first;
    });
  }

  void fill_reverse(std::size_t n) {
    reverse_start_.assign(n + 1, 0);
    for (auto e : entry_) ++reverse_start_[PairEntry::index(e) + 1];
    for (std::size_t j = 0; j < n; ++j) reverse_start_[j + 1] += reverse_start_[j];
    reverse_pair_.resize(entry_.size());
    std::vector<std::uint32_t> next(reverse_start_.begin(), reverse_start_.end() - 1);
    for (std::uint32_t q = 0; q < entry_.size(); ++q) reverse_pair_[next[PairEntry::index(entry_[q])]++] = q;
    reverse_ready_ = true;
  }

  const std::vector<std::uint32_t>& require_reverse(const std::vector<std::uint32_t>& v) const {
    if (!reverse_ready_) throw std::logic_error("PairList: the reverse pairs were not built (call build_reverse)");
    return v;
  }

  double skin_, max_contact_;
  Image<D> ncell_{};
  std::vector<int> cell_of_;
  bool contiguous_ = false;  // the particles are sorted by cell (index_cells)
  std::vector<std::uint32_t> cell_start_, cell_members_;
  std::vector<std::uint32_t> start_, entry_, reverse_start_, reverse_pair_;
  std::vector<std::uint8_t> first_offset_;
  std::vector<LongPair> long_pairs_;
  std::int64_t long_reach_ = 1;
  bool reverse_wanted_ = false, reverse_ready_ = false;
  ForceScratch scratch_;
  std::vector<Vec<D>> build_position_;
  double build_offset_ = 0, build_strain_ = 0;
  std::int64_t builds_ = 0;
};

}  // namespace granflow
