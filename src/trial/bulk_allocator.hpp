#pragma once
// The allocator behind SampleArray (gaitcmp/sample_array.hpp); bulk_allocator.cpp explains the
// measurements behind it. Blocks of 512 KiB or more are mapped directly in whole 2 MiB transparent
// huge pages (madvise MADV_HUGEPAGE): on the virtual machines we measured, first-touching fresh 4 KiB
// pages ran at ~0.15 GB/s and huge pages at ~5 GB/s, so page faults, not decoding, bounded reading.
// Freed blocks (up to 64 MiB) are cached for the next trial. Small blocks use operator new.
#include <cstddef>

namespace gaitcmp::bulk {

void* allocate(std::size_t bytes);
void deallocate(void* p, std::size_t bytes) noexcept;
// Unmaps every cached free block.
void release_cache() noexcept;

}  // namespace gaitcmp::bulk
