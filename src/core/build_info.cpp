// The text of `spsarl --version`, from the generated build_info().
#include "spsarl/build_info.hpp"

namespace spsarl {

std::string version_text() {
  const BuildInfo& b = build_info();
  return std::string("spsarl ") + b.version + "\ncommit " + b.git_describe + " (" + b.git_commit +
         ")\nbuild type " + b.build_type + "\ncompiler " + b.compiler + "\n";
}

}  // namespace spsarl
