#pragma once
// Counts the heap allocations of this process (malloc and its family, which OpenCV's cv::fastMalloc uses, and every
// operator new) while a CountAllocations is alive. counting_allocator.cpp replaces the allocator functions, so link
// it only into an executable of its own.
#include <cstddef>

namespace focusdepth::testing {

std::size_t allocations_so_far();  // since the process started

class CountAllocations {
 public:
  CountAllocations() : start_(allocations_so_far()) {}
  std::size_t count() const { return allocations_so_far() - start_; }

 private:
  std::size_t start_;
};

}  // namespace focusdepth::testing
