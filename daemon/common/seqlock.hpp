#pragma once
// One writer publishes a trivially copyable snapshot; any number of readers copy it without
// blocking the writer (the RT thread publishes status this way, the I/O thread reads it).
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace pointing {

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  // Writer (single thread). Wait-free.
  void store(const T& value) noexcept {
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    copy_words(storage_, &value);
    std::atomic_thread_fence(std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);
  }
  // Reader: retries while a write is in progress; returns false if it never got a clean copy.
  bool load(T& out, int max_tries = 1000) const noexcept {
    for (int i = 0; i < max_tries; ++i) {
      const std::uint64_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 & 1U) continue;
      alignas(T) unsigned char tmp[sizeof(T)];
      copy_words_out(tmp, storage_);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s0) {
        std::memcpy(&out, tmp, sizeof(T));
        return true;
      }
    }
    return false;
  }
  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  // Word-wise relaxed atomics so the concurrent copy is not a data race (TSan-clean).
  static void copy_words(std::atomic<std::uint64_t>* dst, const T* src) noexcept {
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, src, sizeof(T));
    for (std::size_t i = 0; i < kWords; ++i) dst[i].store(buf[i], std::memory_order_relaxed);
  }
  static void copy_words_out(unsigned char* dst, const std::atomic<std::uint64_t>* src) noexcept {
    std::uint64_t buf[kWords];
    for (std::size_t i = 0; i < kWords; ++i) buf[i] = src[i].load(std::memory_order_relaxed);
    std::memcpy(dst, buf, sizeof(T));
  }
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> storage_[kWords] = {};
};

}  // namespace pointing
