#include "gaitcmp/bulk_allocator.hpp"

#include <sys/mman.h>

namespace gaitcmp::detail {

namespace {
constexpr std::size_t kHuge = std::size_t{2} << 20;
}

void* bulk_allocate(std::size_t bytes) {
    if (bytes < kHuge) return ::operator new(bytes);
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    ::madvise(p, bytes, MADV_HUGEPAGE);  // a hint: ignored where THP is off
    return p;
}

void bulk_deallocate(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (bytes < kHuge) ::operator delete(p);
    else ::munmap(p, bytes);
}

}  // namespace gaitcmp::detail
