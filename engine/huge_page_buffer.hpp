#pragma once

// An uninitialized array of doubles for scratch space of tens of megabytes
// (the surrogate analysis' basis table and values). Above 2 MiB it is
// aligned to 2 MiB and advised as a transparent huge page candidate
// (madvise(MADV_HUGEPAGE), Linux): its first touch then takes one page fault
// per 2 MiB instead of one per 4 KiB, and on virtual machines, where every
// fault traps to the hypervisor, those faults cost more than the arithmetic
// done in the array. Where the kernel gives no huge pages (another system,
// transparent huge pages off) it is an ordinary aligned allocation.

#include <cstddef>
#include <memory>
#include <utility>

namespace hps {

class HugePageBuffer {
 public:
  HugePageBuffer() = default;
  // Room for `doubles` values, uninitialized; throws std::bad_alloc.
  explicit HugePageBuffer(std::size_t doubles);
  HugePageBuffer(HugePageBuffer&& other) noexcept
      : data_(std::move(other.data_)), size_(std::exchange(other.size_, 0)) {}
  HugePageBuffer& operator=(HugePageBuffer&& other) noexcept {
    data_ = std::move(other.data_);
    size_ = std::exchange(other.size_, 0);
    return *this;
  }

  double* data() const { return data_.get(); }
  std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(double* p) const noexcept;
  };
  std::unique_ptr<double, Free> data_;
  std::size_t size_ = 0;
};

}  // namespace hps
