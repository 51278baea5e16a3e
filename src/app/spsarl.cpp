// The `spsarl` executable: the command line of spsarl::app::run_cli with the built-in
// environments only.
#include "spsarl/app/cli.hpp"

int main(int argc, char** argv) { return spsarl::app::run_cli(argc, argv); }
