#pragma once
// Heap settings for long-running re-planning processes (the service, the simulator, the
// re-planning benchmark).

namespace auvplan {

/// Keeps freed memory in the process heap instead of returning it to the kernel.
///
/// By default glibc gives the top of the heap back once more than ~128 KB-32 MB is free and
/// maps large blocks afresh, so every re-plan (two G2 Missions of ~1.4 MB) pays a page fault
/// per 4 KB page again: 5-8 ms per Mission on a small VM, more than the re-plan itself.
/// Costs at most the peak heap of one re-plan in resident memory. Returns whether the
/// settings were applied (false without glibc, where it does nothing).
bool retain_freed_memory();

}  // namespace auvplan
