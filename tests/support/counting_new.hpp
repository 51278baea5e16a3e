// A count of every operator new of the test executable that links tests/support/counting_new.cpp
// (the replacement operator new / delete live there, in a translation unit of their own: defined
// beside the tests, GCC 12 inlines them into the callers and warns -Wmismatched-new-delete about
// the std::free that pairs with std::malloc).
#pragma once

namespace spsarl::testing {

/// Allocations so far in this process: every operator new, and every malloc, calloc, realloc
/// and aligned allocation where counts_malloc() (so Eigen's dynamic-size temporaries too).
long allocation_count() noexcept;

/// False under a sanitizer, whose runtime owns malloc: then only operator new is counted.
bool counts_malloc() noexcept;

}  // namespace spsarl::testing
