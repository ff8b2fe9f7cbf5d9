// A zero-initialised array of doubles in 2 MiB-aligned memory the kernel is
// asked to back with transparent huge pages: first touch of a large grid
// then costs a few faults instead of one per 4 KiB page (which dominates
// on VMs where page faults are slow).
#pragma once
#include <sys/mman.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

namespace granflow::analysis {

class HugeBuffer {
 public:
  HugeBuffer() = default;
  explicit HugeBuffer(std::size_t n) : n_(n) {
    constexpr std::size_t kPage = std::size_t(2) << 20;
    const std::size_t bytes = (n * sizeof(double) + kPage - 1) / kPage * kPage;
    void* p = std::aligned_alloc(kPage, bytes);
    if (!p) throw std::bad_alloc();
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: fine if refused
    data_.reset(static_cast<double*>(p));
  }
  double* data() { return data_.get(); }
  const double* data() const { return data_.get(); }
  std::size_t size() const { return n_; }

 private:
  struct Free {
    void operator()(double* p) const { std::free(p); }
  };
  std::unique_ptr<double, Free> data_;
  std::size_t n_ = 0;
};

}  // namespace granflow::analysis
