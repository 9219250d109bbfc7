// SPDX-License-Identifier: MIT
// Scratch memory for the big per-pass buffers (bands of pixels, PNG
// batches): never zero-filled, and from 256 KiB up mapped on its own and
// offered transparent huge pages. std::vector value-initialises every
// element, and its pages fault in 4 KiB at a time: on virtual machines a
// fault costs several microseconds, and the two together took a fifth of a
// run's CPU time (perf: memset and the page-fault handler).
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

namespace wardtone::memory {

namespace detail {
// Raw bytes: at least `bytes`, aligned for any scalar type. Throws
// std::bad_alloc.
void* allocate_pages(std::size_t bytes, std::size_t& mapped_bytes);
void release_pages(void* memory, std::size_t mapped_bytes) noexcept;
}  // namespace detail

template <typename T>
  requires std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>
class PageBuffer {
 public:
  PageBuffer() = default;
  // `count` elements whose values are unspecified until written.
  explicit PageBuffer(std::size_t count) { reset(count); }
  PageBuffer(const PageBuffer&) = delete;
  PageBuffer& operator=(const PageBuffer&) = delete;
  PageBuffer(PageBuffer&& other) noexcept { swap(other); }
  PageBuffer& operator=(PageBuffer&& other) noexcept {
    PageBuffer(std::move(other)).swap(*this);
    return *this;
  }
  ~PageBuffer() { detail::release_pages(data_, mapped_bytes_); }

  // Room for `count` elements, contents not kept; memory is only ever
  // added, so a buffer reused for smaller bands keeps its pages. Throws
  // std::bad_alloc, leaving the buffer empty.
  void reset(std::size_t count) {
    if (count > capacity_) {
      // Emptied first, so that a failed allocation leaves an empty buffer.
      detail::release_pages(data_, mapped_bytes_);
      data_ = nullptr;
      size_ = 0;
      capacity_ = 0;
      mapped_bytes_ = 0;
      if (count > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_alloc();
      data_ = static_cast<T*>(detail::allocate_pages(count * sizeof(T), mapped_bytes_));
      capacity_ = count;
    }
    size_ = count;
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  void swap(PageBuffer& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
    std::swap(mapped_bytes_, other.mapped_bytes_);
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
  std::size_t mapped_bytes_ = 0;  // 0: from operator new
};

}  // namespace wardtone::memory
