// A std::allocator replacement that returns 64-byte aligned storage (one cache line, one AVX-512
// register). Tensor buffers use it so that a vectorised loop over a buffer always starts on the
// same packet boundary: Eigen peels an unaligned head in scalar code, so with the default 16-byte
// alignment the same op on the same values could round differently depending on where the buffer
// happened to live. With every buffer 64-byte aligned the bits depend on the values only.
#pragma once

#include <cstddef>
#include <limits>
#include <new>

namespace voxgrasp {

// Alignment of every Tensor buffer, in bytes (>= EIGEN_MAX_ALIGN_BYTES on AVX-512 builds).
constexpr std::size_t kTensorAlignment = 64;

template <typename T, std::size_t Align = kTensorAlignment>
class AlignedAllocator {
 public:
  static_assert(Align >= alignof(T) && (Align & (Align - 1)) == 0,
                "AlignedAllocator: alignment must be a power of two no smaller than alignof(T)");
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };

  AlignedAllocator() noexcept = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align)));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(Align)); }

  template <typename U>
  bool operator==(const AlignedAllocator<U, Align>&) const noexcept {
    return true;
  }
  template <typename U>
  bool operator!=(const AlignedAllocator<U, Align>&) const noexcept {
    return false;
  }
};

}  // namespace voxgrasp
