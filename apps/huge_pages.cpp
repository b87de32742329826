// Large allocations of the sherd command ask the kernel for transparent huge
// pages. Each first touch of fresh 4 KiB memory costs a page fault (about
// 10 µs on the machines we measured), and a 1M-vertex fragment allocates
// some 250 MB of flat arrays: 0.7 s of its 2.7 s went to page faults. With
// THP in the common "madvise" mode the kernel gives 2 MiB pages only to
// memory marked MADV_HUGEPAGE, so this replaces the global operator new for
// blocks of 2 MiB and more (aligned to 2 MiB and marked); everything else
// goes to malloc as before. Only the CLI does this: the library leaves
// allocation to its users.
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t huge_page = std::size_t{1} << 21;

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
  // Needs malloc to serve this from the heap and keep it after free (see
  // the mallopt calls in main). Faulting 2 MiB pages in once here is far
  // cheaper than faulting the same memory later 4 KiB at a time.
  auto* block = static_cast<char*>(std::malloc(bytes + huge_page));
  if (!block) return;
  auto* aligned = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(block) + huge_page - 1) & ~(huge_page - 1));
  ::madvise(aligned, bytes, MADV_HUGEPAGE);
  // Volatile stores: a memset of memory that is freed unread may be elided.
  volatile char* touch = block;
  for (std::size_t i = 0; i < bytes + huge_page; i += 4096) touch[i] = 0;
  std::free(block);
}

}  // namespace sherd::cli

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
