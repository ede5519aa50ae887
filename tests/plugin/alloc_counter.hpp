#pragma once
// Counts heap allocations, frees and mutex locks made while counting is on. The hooks
// replace malloc & co. for the whole test executable, so they see the plugin's calls too.
namespace vdrum::test {

struct AllocCounts {
  long allocs = 0;
  long frees = 0;
  long locks = 0;
};

void start_counting();
AllocCounts stop_counting();

}  // namespace vdrum::test
