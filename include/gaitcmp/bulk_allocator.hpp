#pragma once
// Allocator for the big per-sample arrays of a Trial. Blocks of 2 MiB or more are mapped directly and
// marked for transparent huge pages (madvise MADV_HUGEPAGE): on the virtual machines we measured,
// first-touching fresh 4 KiB pages ran at ~0.15 GB/s and huge pages at ~5 GB/s, so page faults, not
// decoding, bounded the reading of large trials. Smaller blocks use operator new.
#include <cstddef>
#include <new>
#include <vector>

namespace gaitcmp {

namespace detail {
void* bulk_allocate(std::size_t bytes);
void bulk_deallocate(void* p, std::size_t bytes) noexcept;
}  // namespace detail

template <class T>
struct BulkAllocator {
    using value_type = T;
    BulkAllocator() noexcept = default;
    template <class U>
    BulkAllocator(const BulkAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(detail::bulk_allocate(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { detail::bulk_deallocate(p, n * sizeof(T)); }
    template <class U>
    bool operator==(const BulkAllocator<U>&) const noexcept { return true; }
};

// A std::vector whose storage comes from BulkAllocator.
template <class T>
using bulk_vector = std::vector<T, BulkAllocator<T>>;

}  // namespace gaitcmp
