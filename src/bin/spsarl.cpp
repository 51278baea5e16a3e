// The `spsarl` executable: the command line of spsarl::cli::run_cli with the built-in
// environments only.
#include "spsarl/cli/cli.hpp"

int main(int argc, char** argv) { return spsarl::cli::run_cli(argc, argv); }
