// The message of the exception being handled, whatever its type: for catch (...) blocks that
// must report rather than rethrow (a user's environment code, a terminate handler).
#pragma once

#include <exception>
#include <string>

namespace spsarl {

/// Call only inside a catch block (rethrows the current exception to read it).
inline std::string current_exception_text() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

}  // namespace spsarl
