// Command-line errors in spsarl's voice: CLI11's bare message gets the command's prefix
// ("spsarl train: error: ...") and a hint, e.g. that `--iterations 100` is the config key
// run.iterations, set with `--set run.iterations=100`.
#pragma once

#include <string>
#include <vector>

namespace spsarl::app {

struct CommandLineError {
  std::string command;                ///< the subcommand ("train"), or empty
  std::string message;                ///< CLI11's message
  std::vector<std::string> options;   ///< the command's option names ("--config", "-h", ...)
  std::vector<std::string> set_keys;  ///< the config keys its --set accepts (none: it has no --set)
  std::vector<std::string> args;      ///< the arguments after the command word
};

/// "spsarl <command>: error: <message>\n" and one "spsarl <command>: hint: ...\n" line.
std::string explain(const CommandLineError& e);

}  // namespace spsarl::app
