#include "auvplan/replan/heap.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace auvplan {

void retain_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
#endif
}

}  // namespace auvplan
