// teachbench: the GUI and the command line. Exit codes: 0 ok, 2 bad input or
// usage (the message names the file and what is wrong), 1 internal error.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "app/cli.h"
#include "engine/core/error.h"

int main(int argc, char** argv) {
  try {
    return tb::RunCli(argc, argv);
  } catch (const tb::UserError& e) {
    std::fprintf(stderr, "teachbench: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // a path the user gave that the system refuses (too long, not readable, a
    // loop of links): what() names the path and the reason
    std::fprintf(stderr, "teachbench: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teachbench: internal error: %s\n", e.what());
    return 1;
  }
}
