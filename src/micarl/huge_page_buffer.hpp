// An uninitialised array of T on 2 MB pages where the kernel grants them (transparent huge pages
// asked for with madvise, which is this machine's setting). MicaRL's feature store (hundreds of
// MB, read one column of 20 KB at a time at random minibatch states) and its bf16 copy live in
// one: with 4 KB pages every column read crosses several pages and misses the TLB on each.
// Pages are only touched (allocated) as used. The layout and the arithmetic do not change.
#pragma once
#include <sys/mman.h>

#include <cstdlib>
#include <new>
#include <utility>

namespace micarl {

template <class T>
class HugePageBuffer {
 public:
  static constexpr std::size_t kPage = std::size_t(2) << 20;

  HugePageBuffer() = default;
  explicit HugePageBuffer(std::size_t count) : size_(count) {
    if (count == 0) return;
    const std::size_t bytes = (count * sizeof(T) + kPage - 1) / kPage * kPage;
    void* p = nullptr;
    if (posix_memalign(&p, kPage, bytes) != 0) throw std::bad_alloc();
    madvise(p, bytes, MADV_HUGEPAGE);  // a request: without huge pages the buffer still works
    data_ = static_cast<T*>(p);
  }
  HugePageBuffer(const HugePageBuffer&) = delete;
  HugePageBuffer& operator=(const HugePageBuffer&) = delete;
  HugePageBuffer(HugePageBuffer&& o) noexcept { swap(o); }
  HugePageBuffer& operator=(HugePageBuffer&& o) noexcept {
    swap(o);
    return *this;
  }
  ~HugePageBuffer() { std::free(data_); }

  void swap(HugePageBuffer& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace micarl
