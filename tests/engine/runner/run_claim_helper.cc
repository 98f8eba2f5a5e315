// A second process for the run-claim tests (run_claim_test.cc, replay_cli_test.cc):
//
//   tb_run_claim_helper [--no-flock] [--pause PAUSED GO] claim DIR [HELD]
//   tb_run_claim_helper [--no-flock] [--pause PAUSED GO] replay SCRIPT OUT
//
// --pause: between creating the lock and writing its owner, create the file
// PAUSED and wait until the file GO exists (the state a second claimant must
// not take for stale). claim: claims DIR; with HELD, creates HELD and waits to
// be killed, else releases and exits 0. replay: RunReplay(SCRIPT, OUT).
// Exit 0 ok, 2 UserError (its message on stderr), 1 anything else, 3 a wait
// that never ended.
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "engine/core/error.h"
#include "engine/runner/run_claim.h"
#include "engine/runner/runner.h"
#include "engine/runner/script.h"

namespace {

std::string g_paused, g_go;

void WaitFor(const std::string& path) {
  for (int i = 0; i < 24000; ++i) {  // 120 s: only a test that hangs gets here
    if (std::filesystem::exists(path)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fprintf(stderr, "tb_run_claim_helper: %s never appeared\n", path.c_str());
  std::_Exit(3);
}

void PauseHook(const std::string&) {
  std::ofstream(g_paused) << "paused\n";
  WaitFor(g_go);
}

int Usage() {
  std::fprintf(stderr, "usage: tb_run_claim_helper [--no-flock] [--pause PAUSED GO] (claim DIR [HELD] | replay SCRIPT OUT)\n");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int i = 1;
  if (i < argc && std::string(argv[i]) == "--no-flock") tb::SetRunClaimWithoutFlockForTest(true), ++i;
  if (i + 2 < argc && std::string(argv[i]) == "--pause") {
    g_paused = argv[i + 1];
    g_go = argv[i + 2];
    tb::SetRunClaimTestHook(PauseHook);
    i += 3;
  }
  if (i + 1 >= argc) return Usage();
  const std::string what = argv[i];
  try {
    if (what == "claim") {
      tb::RunFolderClaim claim(argv[i + 1]);
      if (i + 2 < argc) {
        std::ofstream(argv[i + 2]) << "held\n";
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // until killed
      }
      return 0;
    }
    if (what == "replay" && i + 2 < argc) {
      const tb::ReplayResult r = tb::RunReplay(tb::LoadReplayScript(argv[i + 1]).at(0), argv[i + 2]);
      return r.status.ok() ? 0 : 1;
    }
    return Usage();
  } catch (const tb::UserError& e) {
    std::fprintf(stderr, "tb_run_claim_helper: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tb_run_claim_helper: %s\n", e.what());
    return 1;
  }
}
