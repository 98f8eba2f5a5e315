// The command-line interface: subcommands and their options (CLI11).
#pragma once

namespace tb {

// Parses the arguments and runs the command. Throws UserError for bad input.
int RunCli(int argc, char** argv);

}  // namespace tb
