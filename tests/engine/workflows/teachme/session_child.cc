// The child process of the kill tests (session_test.cc): opens (or creates) a
// teaching session, confirms frames from the first untaught one and prints
// "confirmed N updating U" after each, then waits to be killed.
//
//   tb_teach_session_child SESSION CLIP MODELS CONFIRMS UPDATE_EVERY
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>

#include "engine/workflows/teachme/session.h"
#include "tests/engine/workflows/teachme/session_test_util.h"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s SESSION CLIP MODELS CONFIRMS UPDATE_EVERY\n", argv[0]);
    return 2;
  }
  try {
    const std::string dir = argv[1];
    std::unique_ptr<tb::TeachMeSession> s;
    if (std::filesystem::exists(dir + "/session.json")) {
      s = tb::TeachMeSession::Open(dir);
    } else {
      tb::TeachMeSessionOptions o;
      o.clip = argv[2];
      o.models = argv[3];
      o.update_every = std::atoi(argv[5]);
      o.eval_frames = 50;
      s = tb::TeachMeSession::Create(dir, o);
    }
    const int confirms = std::atoi(argv[4]);
    for (int n = 1; n <= confirms; ++n) {
      const int f = s->firstUntaught();
      if (f >= s->frames()) break;
      s->confirm(f, tb::SessionTestPose(f));
      std::printf("confirmed %d updating %d\n", n, s->updating() ? 1 : 0);
      std::fflush(stdout);
    }
    std::printf("done\n");
    std::fflush(stdout);
    for (;;) ::pause();  // killed here at the latest
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
