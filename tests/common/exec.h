// Runs a command line through the shell and captures its exit code, stdout
// and stderr: the CLI tests run the real teachbench executable with it.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace tb::test {

struct ExecResult {
  int code = -1;
  std::string out, err;
};

inline ExecResult Exec(const std::string& command) {
  static int counter = 0;
  const std::string err_path = (std::filesystem::temp_directory_path() /
                                ("tb_exec_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
                                   .string();
  const std::string cmd = command + " 2>" + err_path;
  ExecResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int status = pclose(p);
  if (FILE* e = fopen(err_path.c_str(), "r")) {
    while (size_t n = fread(buf, 1, sizeof buf, e)) r.err.append(buf, n);
    fclose(e);
  }
  std::filesystem::remove(err_path);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace tb::test
