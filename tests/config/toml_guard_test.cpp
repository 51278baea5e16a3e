// Non-ASCII text where TOML allows none is refused before toml++ sees it (src/config/toml_guard.hpp:
// toml++ 3.3.0 reaches __builtin_unreachable() on such input; found by tests/fuzz/fuzz_config),
// and non-ASCII text in strings and comments is still accepted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spsarl/config/config.hpp"

namespace spsarl::config {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_config(text, "cfg.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlGuard, NonAsciiOutsideStringsIsAnErrorWithItsPosition) {
  // The fuzzer's input: a Greek capital alpha right after a value.
  EXPECT_THAT(error_of("[policy]\noutput_scaling = 0\xce\x91\n"),
              HasSubstr("cfg.toml:2:19: invalid TOML: a non-ASCII character outside a string or comment"));
  EXPECT_THAT(error_of("[run]\nname = \"a\" \xc3\xa9\n"), HasSubstr("cfg.toml:2:12: invalid TOML: a non-ASCII"));
  EXPECT_THAT(error_of("[r\xc3\xbcn]\n"), HasSubstr("cfg.toml:1:3:"));
  // A quote inside a bare value does not open a string (the fuzzer's second input).
  EXPECT_THAT(error_of("#n\ns=5_'p\xef\xbb\xaf"), HasSubstr("cfg.toml:2:7: invalid TOML: a non-ASCII"));
  // NUL and '=' inside a value (the fuzzer's third input).
  EXPECT_THAT(error_of(std::string("s=5_\0\0Ms='5_\xef\xbb\xaf'\n", 15)), HasSubstr("cfg.toml:1:13: invalid TOML: a non-ASCII"));
  EXPECT_THAT(error_of("s=5_='\xc3\xa9'\n"), HasSubstr("cfg.toml:1:7: invalid TOML: a non-ASCII"));
  EXPECT_THAT(error_of("s='a'\xc3\xa9\n"), HasSubstr("cfg.toml:1:6: invalid TOML: a non-ASCII"));
  // toml++ tests the character after a backslash, and after a line-ending backslash's blanks.
  EXPECT_THAT(error_of("[run]\nname = \"\\\xc3\xa9\"\n"), HasSubstr("cfg.toml:2:10: invalid TOML: a non-ASCII"));
  EXPECT_THAT(error_of("[run]\nname = \"\"\"a\\\n  \xc3\xa9\"\"\"\n"), HasSubstr("cfg.toml:3:3: invalid TOML: a non-ASCII"));
}

// Validation, not the guard, refuses these names (run.name allows only [A-Za-z0-9_.-]).
TEST(TomlGuard, NonAsciiInStringsAndCommentsIsAccepted) {
  const auto guard_passed = [](const std::string& e) {
    return e.find("run.name") != std::string::npos && e.find("non-ASCII") == std::string::npos;
  };
  EXPECT_TRUE(guard_passed(error_of("# caf\xc3\xa9 \xce\x91\n[run] # \xe2\x82\xac\nname = \"caf\xc3\xa9 \\\" \xce\x91\"\n")));
  EXPECT_TRUE(guard_passed(error_of("[run]\nname = 'sp\xc3\xa9'\n")));
  // Multi-line strings, closed by three quotes that may follow up to two quotes of content.
  EXPECT_TRUE(guard_passed(error_of("[run]\nname = \"\"\"\nx\xc3\xa9\"\"\"\"\"\nseed = 1 # \xc3\xa9\n")));
  EXPECT_TRUE(guard_passed(error_of("[run]\nname = \'\'\'\xc3\xa9\'\'\'\n")));
  EXPECT_THAT(error_of("[\"r\xc3\xbcn\"]\n"), ::testing::Not(HasSubstr("non-ASCII")));  // a quoted key
  EXPECT_TRUE(guard_passed(error_of("[run]\nname = [ \"a\", 'b\xc3\xa9' ]\n")) ||
              error_of("[run]\nname = [ \"a\", 'b\xc3\xa9' ]\n").find("non-ASCII") == std::string::npos);
  EXPECT_TRUE(guard_passed(error_of("[run]\nname = \"a\\\"\xc3\xa9\"\n")));  // an escaped quote
  EXPECT_TRUE(guard_passed(error_of("[run]\nname='\xc3\xa9'\n")));                 // no blanks around =
  EXPECT_THAT(error_of("[spsa]\nl = { output = 1e-3,\n all='\xc3\xa9' }\n"), ::testing::Not(HasSubstr("non-ASCII")));
  EXPECT_THAT(error_of("[run]\nname = [\n 1,\n '\xc3\xa9' ]\n"), ::testing::Not(HasSubstr("non-ASCII")));
}

TEST(TomlGuard, NonAsciiSetValueIsABareWord) {
  EXPECT_THAT(error_of("", {"run.name=caf\xc3\xa9"}), HasSubstr("run.name"));
  EXPECT_THAT(error_of("", {"run.name=caf\xc3\xa9"}), ::testing::Not(HasSubstr("non-ASCII")));
  EXPECT_THAT(error_of("", {"run.name=\"\xc3\xa9\""}), ::testing::Not(HasSubstr("non-ASCII")));
  EXPECT_THAT(error_of("", {"run.name=5_='\xc3\xa9'"}), HasSubstr("run.name"));  // a bare word, no UB
}

}  // namespace
}  // namespace spsarl::config
