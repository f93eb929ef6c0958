#include "hps/huge_page_buffer.hpp"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hps {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kCacheLine = 64;

std::size_t round_up(std::size_t bytes, std::size_t to) { return (bytes + to - 1) / to * to; }

}  // namespace

HugePageBuffer::HugePageBuffer(std::size_t doubles) : size_(doubles) {
  if (doubles == 0) return;
  if (doubles > (static_cast<std::size_t>(-1) - kHugePage) / sizeof(double)) throw std::bad_alloc();
  const std::size_t bytes = doubles * sizeof(double);
  const std::size_t alignment = bytes >= kHugePage ? kHugePage : kCacheLine;
  const std::size_t rounded = round_up(bytes, alignment);
  void* p = std::aligned_alloc(alignment, rounded);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Only advice: refused (no transparent huge pages), the buffer is as good.
  if (alignment == kHugePage) static_cast<void>(madvise(p, rounded, MADV_HUGEPAGE));
#endif
  data_.reset(static_cast<double*>(p));
}

void HugePageBuffer::Free::operator()(double* p) const noexcept { std::free(p); }

}  // namespace hps
