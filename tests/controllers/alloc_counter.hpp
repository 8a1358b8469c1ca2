// Counts heap allocations in the test binary (global operator new is replaced in
// alloc_counter.cpp), so a test can assert that a hot path never allocates.
#pragma once

#include <cstdint>

namespace echelon::test {
std::uint64_t allocation_count();
}
