// Large allocations of the `emu` command on transparent huge pages (issue #12, the fixed cost of
// a run).
//
// A run allocates a few buffers of megabytes: the SST25VF064C's 8 MiB array (filled with 0xFF
// at power-up), the truth tables, the PC side's rows. Each 4 KiB page of them costs a page fault
// on first touch, and on the 2-core Debian 12 VM the project is measured on a fault costs about
// 10-15 us: 8 MiB filled took 28 ms, the same on 2 MiB pages 0.75 ms (docs/performance.md,
// "The fixed cost of a run"). Linux's default THP mode is `madvise`: a region gets huge pages
// only when asked. So the replaceable global operator new ([new.delete.single]) asks for
// allocations of 8 MiB and more (below): aligned to 2 MiB, rounded up to whole huge pages, advised
// MADV_HUGEPAGE. Everything else, and every operator delete, goes to malloc/free as the
// default does. Where the kernel has no THP the advice fails harmlessly and the memory is
// ordinary pages.
//
// Addresses never reach an output (DESIGN.md, Determinism), so this changes no byte. Not under
// the sanitizers: they replace operator new themselves to track every allocation.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define EMU_NO_HUGE_PAGE_NEW 1
#endif
#endif
#ifndef EMU_NO_HUGE_PAGE_NEW
#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;  // x86-64 PMD page; also arm64 with 4 KiB pages
// Only allocations of 8 MiB and more: a huge page is resident whole once touched, so a vector
// of a few MiB half used would waste up to a page; at 2 MiB night_sleep's peak RSS grew from
// 171 MB to 199 MB (of its 200 MB target), at 8 MiB it does not (docs/performance.md).
constexpr std::size_t kHugeFrom = std::size_t{8} << 20;

void* allocate(std::size_t n) {
    if (n == 0) n = 1;
    if (n >= kHugeFrom) {
        const std::size_t rounded = (n + kHugePage - 1) / kHugePage * kHugePage;
        if (void* p = std::aligned_alloc(kHugePage, rounded)) {
            (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: EINVAL without THP is fine
            return p;
        }
    }
    if (void* p = std::malloc(n)) return p;
    throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return allocate(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return allocate(n);
    } catch (...) {
        return nullptr;
    }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

#endif
#endif
