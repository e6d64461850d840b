// uuv_wait_device — starts a program once its devices exist: for launches where the device
// is made by another service of the same launch (uuv_vehicle_emulator's ptys in
// configs/launch/hil.yaml and the compose `hil` profile). Replaces itself with the program
// (execv), so the program runs exactly as it would on the vehicle (same pid, same argv).
//
//   uuv_wait_device [--timeout S] PATH... -- PROGRAM [ARGS...]
//
// PROGRAM without a '/' is looked up next to this executable first, then in PATH. Exit 1
// when a PATH is still missing after the timeout (default 30 s), 2 for a bad command line,
// 127 when PROGRAM cannot be executed; SIGINT/SIGTERM while waiting: exit 130/143.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

int usage(const char* why) {
  std::fprintf(
      stderr,
      "uuv_wait_device: %s\nusage: uuv_wait_device [--timeout S] PATH... -- PROGRAM [ARGS...]\n",
      why);
  return 2;
}

std::string exe_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.rfind('/'));
}

}  // namespace

int main(int argc, char** argv) {
  double timeout_s = 30.0;
  std::vector<std::string> paths;
  int i = 1;
  for (; i < argc && std::strcmp(argv[i], "--") != 0; ++i) {
    if (std::strcmp(argv[i], "--timeout") == 0) {
      if (i + 1 >= argc) return usage("--timeout needs a value");
      char* end = nullptr;
      timeout_s = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !(timeout_s > 0))
        return usage("--timeout must be a positive number of seconds");
    } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      usage("starts PROGRAM once every PATH exists");
      return 0;
    } else {
      paths.emplace_back(argv[i]);
    }
  }
  if (paths.empty()) return usage("no PATH to wait for");
  if (i + 1 >= argc) return usage("no PROGRAM after --");
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (const std::string& p : paths) {
    while (::access(p.c_str(), F_OK) != 0) {
      if (g_signal != 0) return 128 + g_signal;
      if (std::chrono::steady_clock::now() >= end) {
        std::fprintf(stderr,
                     "uuv_wait_device: %s does not exist after %.3g s (is the emulator running?)\n",
                     p.c_str(), timeout_s);
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  char** prog = argv + i + 1;
  if (std::strchr(prog[0], '/') == nullptr) {
    const std::string local = exe_dir() + "/" + prog[0];
    if (::access(local.c_str(), X_OK) == 0) ::execv(local.c_str(), prog);
  }
  ::execvp(prog[0], prog);
  std::fprintf(stderr, "uuv_wait_device: cannot execute %s: %s\n", prog[0], std::strerror(errno));
  return 127;
}
