// A count of every operator new of the test executable that links tests/support/counting_new.cpp
// (the replacement operator new / delete live there, in a translation unit of their own: defined
// beside the tests, GCC 12 inlines them into the callers and warns -Wmismatched-new-delete about
// the std::free that pairs with std::malloc).
#pragma once

namespace spsarl::testing {

/// Allocations through any operator new so far in this process.
long allocation_count() noexcept;

}  // namespace spsarl::testing
