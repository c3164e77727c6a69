#include "auvplan/replan/heap.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace auvplan {

bool retain_freed_memory() {
#if defined(__GLIBC__)
  const bool trim = mallopt(M_TRIM_THRESHOLD, 512 << 20) == 1;
  const bool mmap = mallopt(M_MMAP_THRESHOLD, 64 << 20) == 1;
  return trim && mmap;
#else
  return false;
#endif
}

}  // namespace auvplan
