#pragma once
// Allocator for the big per-sample arrays of a Trial (src/trial/bulk_allocator.cpp explains the
// measurements behind it). Blocks of 512 KiB or more are mapped directly in whole 2 MiB transparent
// huge pages (madvise MADV_HUGEPAGE): on the virtual machines we measured, first-touching fresh 4 KiB
// pages ran at ~0.15 GB/s and huge pages at ~5 GB/s, so page faults, not decoding, bounded reading.
// Freed blocks (up to 64 MiB) are cached for the next trial. Small blocks use operator new.
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace gaitcmp {

namespace detail {
void* bulk_allocate(std::size_t bytes);
void bulk_deallocate(void* p, std::size_t bytes) noexcept;
// Unmaps every cached free block (benchmarks use it to measure reads into fresh memory).
void bulk_release_cache() noexcept;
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
    // Value-less construction default-initialises: resize(n) on a vector of numbers leaves the new
    // elements uninitialised (like new T[n]), so a decoder that writes every element does not pay
    // for zeroing them first. resize(n, value) and assign(n, value) fill as usual.
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

// A std::vector whose storage comes from BulkAllocator (see construct() above for resize(n)).
template <class T>
using bulk_vector = std::vector<T, BulkAllocator<T>>;

}  // namespace gaitcmp
