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

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
