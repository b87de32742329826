// Large allocations of the sherd command ask the kernel for transparent huge
// pages. Each first touch of fresh 4 KiB memory costs a page fault (about
// 10 µs on the machines we measured), and a 1M-vertex fragment allocates
// some 250 MB of flat arrays: 0.7 s of its 2.7 s went to page faults. With
// THP in the common "madvise" mode the kernel gives 2 MiB pages only to
// memory marked MADV_HUGEPAGE, so this replaces the global operator new for
// blocks of 2 MiB and more (aligned to 2 MiB and marked); everything else
// goes to malloc as before. Only the CLI does this: the library leaves
// allocation to its users.
#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t huge_page = std::size_t{1} << 21;

/// Blocks of this size and more (the per-vertex arrays of a large scan) are
/// mapped each on its own and handed back when freed. Kept in the heap,
/// they left it full of holes too small for the next stage's arrays: the
/// 3.94M-vertex brick peaked at 1,132 MiB with them there and at 886 MiB
/// mapped, and the 985k brick spent half the time in the kernel (0.19 s
/// against 0.36 s; their 2 MiB pages are faulted in whole, see allocate).
constexpr int own_mapping = 4 << 20;

/// Faults in the pages of [begin, begin + bytes) for writing: in one call
/// where the kernel can (Linux 5.14), else one store per page.
void populate(char* begin, std::size_t bytes) {
  if (::madvise(begin, bytes, MADV_POPULATE_WRITE) == 0) return;
  // Volatile stores: a memset of memory that is freed unread may be elided.
  volatile char* touch = begin;
  for (std::size_t i = 0; i < bytes; i += 4096) touch[i] = 0;
}

void* allocate(std::size_t bytes) {
  if (bytes >= huge_page) {
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    if (void* p = std::aligned_alloc(huge_page, rounded)) {
      ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure changes nothing
      return p;
    }
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(bytes ? bytes : 1)) return p;
  throw std::bad_alloc();
}

}  // namespace

namespace sherd::cli {

void prefault_heap(std::size_t bytes) {
  // malloc serves this block from the heap (not a mapping of its own) and
  // keeps it there after the free (M_TRIM_THRESHOLD, set_heap_policy), so later
  // allocations reuse the pages faulted in here.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  if (auto* block = static_cast<char*>(std::malloc(bytes + huge_page))) {
    const auto address = reinterpret_cast<std::uintptr_t>(block);
    auto* aligned = reinterpret_cast<char*>((address + huge_page - 1) & ~(huge_page - 1));
    auto* page = reinterpret_cast<char*>((address + 4095) & ~std::uintptr_t{4095});
    // From the first 2 MiB boundary on huge pages; the head below it (up to
    // 2 MiB, the heap's next allocations) on 4 KiB pages, populated in one
    // call: one by one, their faults cost 8 µs each here, up to 4 ms.
    ::madvise(aligned, bytes, MADV_HUGEPAGE);  // advice only: failure changes nothing
    populate(page, static_cast<std::size_t>(aligned - page) + bytes);
    std::free(block);
  }
  mallopt(M_MMAP_THRESHOLD, own_mapping);
}

void set_heap_policy() {
  // Freed memory stays in the process for the next stage instead of going
  // back to the kernel: every fresh page costs a fault (~8 µs here), and
  // the stages allocate and free their temporaries in turn. Measured: see
  // bench/README.md.
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, own_mapping);
}

}  // namespace sherd::cli

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
