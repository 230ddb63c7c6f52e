#include "bulk_allocator.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace gaitcmp::bulk {

namespace {

constexpr std::size_t kSmall = std::size_t{64} << 10;  // below: plain operator new
constexpr std::size_t kHuge = std::size_t{2} << 20;    // huge-page size
constexpr std::size_t kHugeFrom = std::size_t{512} << 10;  // blocks from here get whole huge pages
constexpr std::size_t kCacheBytes = std::size_t{64} << 20;

// Blocks are rounded up to size classes (four per power of two) so that a freed block fits the next
// trial of a similar size; from 512 KiB they are rounded to whole 2 MiB huge pages. Up to 64 MiB of
// freed blocks are kept mapped and reused, so a series of reads re-touches warm pages. Both because
// fresh 4 KiB pages cost ~10-25 us each to fault in on the virtual machines we measured: reading the
// 1.5 MB PiG trial into fresh memory took 8.4 ms with 4 KiB pages and 1.3 ms with huge pages
// (bench_read_c3d, read_file_cold). The price is up to ~1.5 MiB of extra resident memory for a block
// just above 512 KiB.
std::size_t size_class(std::size_t bytes) {
    const std::size_t step = std::max<std::size_t>(4096, std::bit_floor(bytes) / 4);
    const std::size_t c = (bytes + step - 1) / step * step;
    return c >= kHugeFrom ? (c + kHuge - 1) / kHuge * kHuge : c;
}

struct Cache {
    std::mutex mutex;
    std::vector<std::pair<void*, std::size_t>> blocks;  // (address, size class)
    std::size_t bytes = 0;
};

Cache& cache() {
    static Cache* c = new Cache;  // never destroyed: blocks may be freed during static destruction
    return *c;
}

void* map_block(std::size_t cls) {
    // Below 2 MiB, MAP_POPULATE faults every page in within the one system call, far cheaper than one
    // page-fault exception per 4 KiB page; from 2 MiB, huge pages are asked for instead (populating
    // first would fix 4 KiB pages).
    const int populate = cls >= kHuge ? 0 : MAP_POPULATE;
    void* p = ::mmap(nullptr, cls, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | populate, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    if (cls >= kHuge) ::madvise(p, cls, MADV_HUGEPAGE);  // a hint: ignored where THP is off
    return p;
}

}  // namespace

void* allocate(std::size_t bytes) {
    if (bytes < kSmall) return ::operator new(bytes);
    const std::size_t cls = size_class(bytes);
    {
        Cache& c = cache();
        std::lock_guard lock(c.mutex);
        auto it = std::find_if(c.blocks.begin(), c.blocks.end(), [&](const auto& b) { return b.second == cls; });
        if (it != c.blocks.end()) {
            void* p = it->first;
            c.bytes -= cls;
            c.blocks.erase(it);
            return p;
        }
    }
    return map_block(cls);
}

void deallocate(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (bytes < kSmall) {
        ::operator delete(p);
        return;
    }
    const std::size_t cls = size_class(bytes);
    {
        Cache& c = cache();
        std::lock_guard lock(c.mutex);
        if (c.bytes + cls <= kCacheBytes) {
            c.blocks.emplace_back(p, cls);
            c.bytes += cls;
            return;
        }
    }
    ::munmap(p, cls);
}

void release_cache() noexcept {
    Cache& c = cache();
    std::lock_guard lock(c.mutex);
    for (const auto& [p, cls] : c.blocks) ::munmap(p, cls);
    c.blocks.clear();
    c.bytes = 0;
}

}  // namespace gaitcmp::bulk
