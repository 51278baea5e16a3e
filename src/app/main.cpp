// The `spsarl` command line: dispatches to the subcommands in src/app/commands.
#include <cstdio>

int main() {
  std::puts("spsarl: no commands yet");
  return 0;
}
