#include "auvplan/replan/heap.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace {

// The settings are process-wide and harmless to apply in a test process.
TEST(RetainFreedMemory, AppliesTheHeapSettingsOnGlibc) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ASan's allocator replaces glibc malloc: mallopt does nothing there";
#elif defined(__GLIBC__)
  EXPECT_TRUE(auvplan::retain_freed_memory());
#else
  EXPECT_FALSE(auvplan::retain_freed_memory());
#endif
}

}  // namespace
