#include "engine/runner/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace tb {

namespace {

struct Running {
  int job = -1;
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  std::string line;  // partial stdout line
};

void HandleOutLine(const std::string& line, int job, WorkerOutcome& o,
                   const std::function<void(int, double)>& on_progress) {
  if (line.rfind("progress ", 0) == 0) {
    if (on_progress) on_progress(job, std::atof(line.c_str() + 9));
    return;
  }
  o.out += line;
  o.out += '\n';
}

}  // namespace

std::vector<WorkerOutcome> RunWorkerProcesses(const std::vector<WorkerJob>& list, int jobs,
                                              const std::function<void(int, double)>& on_progress,
                                              const std::function<void(int, const WorkerOutcome&)>& on_done,
                                              const std::atomic<bool>* cancel) {
  if (jobs < 1) jobs = 1;
  std::vector<WorkerOutcome> outcomes(list.size());
  std::vector<Running> running;
  size_t next = 0;
  auto start = [&](int job) {
    int out_pipe[2], err_pipe[2];
    if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
    std::vector<char*> argv;
    for (const std::string& a : list[size_t(job)].argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    if (rc != 0) {
      ::close(out_pipe[0]);
      ::close(err_pipe[0]);
      throw std::runtime_error("cannot start " + list[size_t(job)].argv[0] + ": " + std::strerror(rc));
    }
    running.push_back({job, pid, out_pipe[0], err_pipe[0], {}});
    outcomes[size_t(job)].pid = pid;
  };
  auto cancelled = [cancel] { return cancel && cancel->load(std::memory_order_relaxed); };

  while (next < list.size() || !running.empty()) {
    if (cancelled()) {
      for (Running& r : running) {
        ::kill(r.pid, SIGTERM);
        for (int* fd : {&r.out_fd, &r.err_fd}) {
          if (*fd >= 0) ::close(*fd);
          *fd = -1;
        }
        int status = 0;
        while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
        }
        WorkerOutcome& o = outcomes[size_t(r.job)];
        o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
        o.killed = true;
      }
      running.clear();
      break;
    }
    while (int(running.size()) < jobs && next < list.size()) start(int(next++));
    std::vector<pollfd> fds;
    for (const Running& r : running) {
      if (r.out_fd >= 0) fds.push_back({r.out_fd, POLLIN, 0});
      if (r.err_fd >= 0) fds.push_back({r.err_fd, POLLIN, 0});
    }
    if (!fds.empty() && ::poll(fds.data(), nfds_t(fds.size()), cancel ? 50 : 1000) < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    char buf[4096];
    for (Running& r : running) {
      WorkerOutcome& o = outcomes[size_t(r.job)];
      for (int* fd : {&r.out_fd, &r.err_fd}) {
        if (*fd < 0) continue;
        bool ready = false;
        for (const pollfd& p : fds)
          if (p.fd == *fd && (p.revents & (POLLIN | POLLHUP | POLLERR))) ready = true;
        if (!ready) continue;
        ssize_t n = ::read(*fd, buf, sizeof buf);
        if (n <= 0) {
          ::close(*fd);
          *fd = -1;
          continue;
        }
        if (fd == &r.err_fd) {
          o.err.append(buf, size_t(n));
          continue;
        }
        for (ssize_t i = 0; i < n; ++i) {
          if (buf[i] == '\n') {
            HandleOutLine(r.line, r.job, o, on_progress);
            r.line.clear();
          } else {
            r.line += buf[i];
          }
        }
      }
    }
    // reap children whose pipes are closed
    for (size_t i = 0; i < running.size();) {
      Running& r = running[i];
      if (r.out_fd >= 0 || r.err_fd >= 0) {
        ++i;
        continue;
      }
      WorkerOutcome& o = outcomes[size_t(r.job)];
      if (!r.line.empty()) HandleOutLine(r.line, r.job, o, on_progress);
      int status = 0;
      while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
      }
      o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
      if (on_done) on_done(r.job, o);
      running.erase(running.begin() + long(i));
    }
  }
  return outcomes;
}

}  // namespace tb
