// uuv_launch — starts every service of a launch file, prefixes their output, and stops them
// all on Ctrl-C/SIGTERM, when the `stop_when` service exits, or when a required service dies.
//
//   uuv_launch configs/launch/sim.yaml [--bin-dir DIR] [--domain N] [--grace S]
//              [--max-restarts N] [--restart-delay S] [--keystore DIR | --insecure-open-domain]
//
// DDS-Security (the launch file's `security:`, docs/security.md): with `mode: required` the
// launcher makes the keystore when it is missing (uuv_keys init + add --all), issues missing
// identities, checks the identities of the launch's services (uuv_keys check) and only then
// starts them, each with $UUV_SECURITY and its name as identity; when the keystore cannot be
// made or fails its check it starts nothing (exit 1). --keystore DIR secures the launch with
// DIR instead of the file's keystore. An open domain (`mode: open`, or --insecure-open-domain)
// logs a WARNING at every start: any participant on the domain can command the thrusters.
//
// A service marked `restart: true` in the launch file is started again when it dies (killed
// by a signal, or exit code other than 0, 2 and 127 — 0 is a requested stop, 2 a bad command
// line or file and 127 a program that cannot be started, which a restart would not fix), after
// --restart-delay s, at most --max-restarts times; only when they are used up does its death count
// (required: the launch stops).
//
// Exit code: the `stop_when` service's exit code when it ended the launch; 1 when a required
// service died unexpectedly (or could not be started, or the keystore of a secured launch
// could not be made or failed its check); 2 for a bad launch file or command line; 130/143
// after SIGINT/SIGTERM.
// Lines a service prints starting with "status: " are shown as one live line when stdout is
// a terminal (and every 5 s otherwise). The last line starting with "speed: " (the mission
// planner prints "speed: X s simulated in Y s wall time = Z x real time" at its end) is
// repeated as the launch's last line: a lockstep run reports how fast it ran.
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "keystore.hpp"
#include "uuv/config/launch_config.hpp"

namespace {

namespace fs = std::filesystem;

int g_sig_pipe[2] = {-1, -1};
volatile sig_atomic_t g_signal = 0;

void on_signal(int sig) {
  g_signal = sig;
  const char c = 1;
  [[maybe_unused]] auto n = write(g_sig_pipe[1], &c, 1);
}

struct Child {
  std::string name;
  bool required = true;
  pid_t pid = -1;
  int out_fd = -1;
  std::string buffer;
  bool exited = false;
  int status = 0;
  const char* color = "";
  const uuv::config::ServiceSpec* spec = nullptr;
  int restarts = 0;
  bool restart_pending = false, gave_up = false;
  std::chrono::steady_clock::time_point restart_at{};
};

const char* kColors[] = {"\033[36m", "\033[32m", "\033[33m", "\033[35m",
                         "\033[34m", "\033[91m", "\033[96m"};

std::string resolve_exec(const std::string& exec, const std::string& bin_dir) {
  if (exec.find('/') != std::string::npos) return exec;
  const fs::path p = fs::path(bin_dir) / exec;
  if (fs::exists(p)) return p.string();
  return exec;  // execvp searches PATH
}

std::string self_dir() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "." : p.parent_path().string();
}

class Launcher {
 public:
  Launcher(const uuv::config::LaunchSpec& spec, std::string bin_dir, double grace_s,
           int max_restarts, double restart_delay_s)
      : spec_(spec),
        bin_dir_(std::move(bin_dir)),
        grace_s_(grace_s),
        max_restarts_(max_restarts),
        restart_delay_(std::chrono::milliseconds(static_cast<long>(restart_delay_s * 1000))),
        tty_(isatty(STDOUT_FILENO)) {}

  bool start_all() {
    std::size_t i = 0;
    for (const auto& s : spec_.services) {
      Child c;
      c.name = s.name;
      c.required = s.required;
      c.spec = &s;
      c.color = tty_ ? kColors[i++ % (sizeof kColors / sizeof *kColors)] : "";
      if (!spawn(s, c)) return false;
      width_ = std::max(width_, s.name.size());
      children_.push_back(std::move(c));
    }
    return true;
  }

  int run() {
    int exit_code = 0;
    bool stopping = false;
    std::string why;
    auto deadline = std::chrono::steady_clock::time_point::max();
    for (;;) {
      std::vector<pollfd> fds;
      fds.push_back({g_sig_pipe[0], POLLIN, 0});
      for (auto& c : children_)
        if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
      poll(fds.data(), fds.size(), 100);
      if (fds[0].revents & POLLIN) {
        char b[16];
        [[maybe_unused]] auto n = read(g_sig_pipe[0], b, sizeof b);
      }
      for (std::size_t k = 1; k < fds.size(); ++k)
        if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) drain(fds[k].fd);
      reap();

      if (!stopping && g_signal) {
        stopping = true;
        exit_code = 128 + g_signal;
        why = std::string("received ") + strsignal(g_signal);
      }
      if (!stopping) {
        for (auto& c : children_) {
          if (!c.exited) continue;
          if (c.restart_pending || schedule_restart(c)) continue;
          const int code = WIFEXITED(c.status) ? WEXITSTATUS(c.status) : 128 + WTERMSIG(c.status);
          if (c.name == spec_.stop_when) {
            stopping = true;
            exit_code = code;
            why = c.name + " finished with exit code " + std::to_string(code);
            break;
          }
          if (c.required) {
            stopping = true;
            exit_code = 1;
            why = "required service " + c.name + " died unexpectedly (" + describe(c.status) + ")";
            break;
          }
        }
      }
      if (!stopping) restart_due();
      if (stopping && deadline == std::chrono::steady_clock::time_point::max()) {
        clear_status();
        std::fprintf(stderr, "[launch] stopping all services: %s\n", why.c_str());
        signal_all(SIGTERM);
        deadline = std::chrono::steady_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(grace_s_ * 1000));
      }
      if (stopping && all_exited()) break;
      if (stopping && std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "[launch] grace period over: SIGKILL to what is left\n");
        signal_all(SIGKILL);
        deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      }
    }
    for (auto& c : children_) drain(c.out_fd);
    clear_status();
    for (const auto& c : children_)
      std::fprintf(stderr, "[launch] %-*s %s\n", static_cast<int>(width_), c.name.c_str(),
                   describe(c.status).c_str());
    if (!speed_.empty())
      std::fprintf(stderr, "[launch] %s clock, %s\n", uuv::config::to_string(spec_.clock),
                   speed_.c_str());
    return exit_code;
  }

  void kill_all() { signal_all(SIGKILL); }

 private:
  /// A restartable service that died (not a requested stop, not a usage error) with
  /// restarts left: schedule its restart and say so. False when it is not restarted.
  bool schedule_restart(Child& c) {
    if (!c.spec->restart || c.name == spec_.stop_when || c.restarts >= max_restarts_) {
      if (c.spec->restart && c.restarts >= max_restarts_ && !c.gave_up) {
        c.gave_up = true;
        clear_status();
        std::fprintf(stderr, "[launch] %s died again (%s): no restarts left (--max-restarts %d)\n",
                     c.name.c_str(), describe(c.status).c_str(), max_restarts_);
      }
      return false;
    }
    if (WIFEXITED(c.status) &&
        (WEXITSTATUS(c.status) == 0 || WEXITSTATUS(c.status) == 2 || WEXITSTATUS(c.status) == 127))
      return false;
    c.restart_pending = true;
    c.restart_at = std::chrono::steady_clock::now() + restart_delay_;
    clear_status();
    std::fprintf(stderr, "[launch] %s died (%s): restarting it (%d of %d)\n", c.name.c_str(),
                 describe(c.status).c_str(), c.restarts + 1, max_restarts_);
    return true;
  }

  void restart_due() {
    const auto now = std::chrono::steady_clock::now();
    for (auto& c : children_) {
      if (!c.restart_pending || now < c.restart_at) continue;
      while (c.out_fd >= 0) drain(c.out_fd);  // the dead process's last output
      c.buffer.clear();
      c.restart_pending = false;
      c.exited = false;
      c.status = 0;
      ++c.restarts;
      if (!spawn(*c.spec, c)) {
        c.exited = true;
        c.status = 127 << 8;
      }
    }
  }

  static std::string describe(int status) {
    if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
    return "ended";
  }

  bool spawn(const uuv::config::ServiceSpec& s, Child& c) {
    int pipefd[2];
    if (pipe(pipefd) != 0) return false;
    const std::string exe = resolve_exec(s.exec, bin_dir_);
    const pid_t pid = fork();
    if (pid < 0) {
      std::fprintf(stderr, "[launch] fork failed: %s\n", std::strerror(errno));
      return false;
    }
    if (pid == 0) {
      setpgid(0, 0);  // own process group: the launcher decides the shutdown order
      prctl(PR_SET_PDEATHSIG, SIGTERM);  // die with the launcher, even after kill -9
      dup2(pipefd[1], STDOUT_FILENO);
      dup2(pipefd[1], STDERR_FILENO);
      close(pipefd[0]);
      close(pipefd[1]);
      setenv("FASTRTPS_DEFAULT_PROFILES_FILE", spec_.profiles_file.c_str(), 1);
      for (const auto& [k, v] : spec_.env) setenv(k.c_str(), v.c_str(), 1);
      // DDS-Security identity = the service's name; keystore and ownership strength from the
      // launch file (read by uuv::dds::Participant, services/dds/include/uuv/dds/security.hpp).
      setenv("UUV_SECURITY_IDENTITY", s.name.c_str(), 1);
      if (spec_.security_mode == uuv::config::SecurityMode::Required)
        setenv("UUV_SECURITY", spec_.security_dir.c_str(), 1);
      // An explicit open domain is open: no keystore from the launcher's environment either.
      if (spec_.security_mode == uuv::config::SecurityMode::Open) unsetenv("UUV_SECURITY");
      if (s.ownership_strength >= 0)
        setenv("UUV_OWNERSHIP_STRENGTH", std::to_string(s.ownership_strength).c_str(), 1);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(exe.c_str()));
      for (const auto& a : s.args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execvp(exe.c_str(), argv.data());
      std::fprintf(stderr, "cannot start '%s' (%s): %s\n", s.exec.c_str(), exe.c_str(),
                   std::strerror(errno));
      _exit(127);
    }
    close(pipefd[1]);
    c.pid = pid;
    c.out_fd = pipefd[0];
    std::fprintf(stderr, "[launch] started %s (pid %d): %s\n", s.name.c_str(), pid, exe.c_str());
    return true;
  }

  void drain(int fd) {
    if (fd < 0) return;
    for (auto& c : children_) {
      if (c.out_fd != fd) continue;
      char buf[4096];
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) {
        if (!c.buffer.empty()) line(c, c.buffer);
        c.buffer.clear();
        close(fd);
        c.out_fd = -1;
        return;
      }
      c.buffer.append(buf, static_cast<std::size_t>(n));
      std::size_t pos;
      while ((pos = c.buffer.find('\n')) != std::string::npos) {
        line(c, c.buffer.substr(0, pos));
        c.buffer.erase(0, pos + 1);
      }
      return;
    }
  }

  void line(const Child& c, const std::string& text) {
    if (text.rfind("speed: ", 0) == 0) speed_ = text;
    if (text.rfind("status: ", 0) == 0) {
      const std::string s = text.substr(8);
      if (tty_) {
        std::fprintf(stdout, "\r\033[K%s", s.c_str());
        std::fflush(stdout);
        status_shown_ = true;
      } else if (std::chrono::steady_clock::now() - last_status_ > std::chrono::seconds(5)) {
        last_status_ = std::chrono::steady_clock::now();
        std::fprintf(stdout, "[%-*s] %s\n", static_cast<int>(width_), c.name.c_str(), s.c_str());
        std::fflush(stdout);
      }
      return;
    }
    clear_status();
    std::fprintf(stdout, "%s[%-*s]%s %s\n", c.color, static_cast<int>(width_), c.name.c_str(),
                 tty_ ? "\033[0m" : "", text.c_str());
    std::fflush(stdout);
  }

  void clear_status() {
    if (status_shown_) {
      std::fprintf(stdout, "\r\033[K");
      status_shown_ = false;
    }
  }

  void reap() {
    for (auto& c : children_) {
      if (c.exited || c.pid < 0) continue;
      int st = 0;
      if (waitpid(c.pid, &st, WNOHANG) == c.pid) {
        c.exited = true;
        c.status = st;
      }
    }
  }

  void signal_all(int sig) {
    for (auto& c : children_)
      if (!c.exited && c.pid > 0) kill(-c.pid, sig);
  }

  bool all_exited() const {
    for (const auto& c : children_)
      if (!c.exited) return false;
    return true;
  }

  const uuv::config::LaunchSpec& spec_;
  std::string bin_dir_;
  double grace_s_;
  int max_restarts_;
  std::chrono::steady_clock::duration restart_delay_;
  bool tty_;
  bool status_shown_ = false;
  std::size_t width_ = 6;
  std::chrono::steady_clock::time_point last_status_{};
  std::vector<Child> children_;
  std::string speed_;  ///< the last "speed: " line of a service
};

/// The WARNING of an open domain, at every start of a launch that chose one.
void warn_open_domain(const uuv::config::LaunchSpec& spec, const std::string& file, bool by_flag) {
  const std::string why = by_flag ? "--insecure-open-domain" : file + ": security.mode: open";
  std::fprintf(stderr,
               "[launch] WARNING: OPEN DDS DOMAIN %d (%s): no authentication, no access control, "
               "no encryption. Any participant on domain %d can command the thrusters (a writer "
               "of uuv/thrust_command with a higher ownership strength than the controller's "
               "owns the command), publish false vehicle states and setpoints, and read every "
               "message. Secure it: docs/security.md.\n",
               spec.domain_id, why.c_str(), spec.domain_id);
  if (spec.is_vehicle_launch())
    std::fprintf(stderr,
                 "[launch] WARNING: this launch drives the thrusters (service %s) on that open "
                 "domain.\n",
                 spec.thruster_service.c_str());
}

/// Makes or checks the keystore of a secured launch; false (after the message) when it is
/// not usable, and the launch must not start.
bool prepare_security(const uuv::config::LaunchSpec& spec, const std::string& bin_dir,
                      const std::string& origin) {
  const std::string keys = resolve_exec("uuv_keys", bin_dir);
  const uuv::launch::KeystoreReport rep = uuv::launch::prepare_keystore(spec, keys, origin);
  for (const auto& line : rep.log) std::fprintf(stderr, "[launch] security: %s\n", line.c_str());
  if (!rep.error.empty()) {
    std::fprintf(stderr,
                 "uuv_launch: %s\nuuv_launch: the launch is secured (security.mode: required) "
                 "and does not start without a usable keystore; to run on an open domain anyway "
                 "(any participant can then command the thrusters), pass "
                 "--insecure-open-domain\n",
                 rep.error.c_str());
    return false;
  }
  for (const auto& name : rep.without_identity)
    std::fprintf(stderr,
                 "[launch] security: %s has no identity in the keystore's policy: it cannot join "
                 "the secured domain (fine for a service without DDS)\n",
                 name.c_str());
  std::fprintf(stderr, "[launch] security: DDS-Security on, keystore %s\n",
               spec.security_dir.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uuv_launch — run the services of a launch file"};
  std::string file, bin_dir = self_dir();
  int domain = -1;
  double grace = 5.0, restart_delay = 0.5;
  int max_restarts = 5;
  app.add_option("launch_file", file, "launch YAML (e.g. configs/launch/sim.yaml)")->required();
  app.add_option("--bin-dir", bin_dir,
                 "where the service executables are (default: next to uuv_launch)");
  app.add_option("--domain", domain, "override the launch file's domain_id")
      ->check(CLI::Range(0, 232));
  app.add_option("--grace", grace, "seconds between SIGTERM and SIGKILL at shutdown")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--max-restarts", max_restarts, "restarts of each `restart: true` service")
      ->check(CLI::Range(0, 1000));
  app.add_option("--restart-delay", restart_delay,
                 "seconds between a restartable service's death and its restart")
      ->check(CLI::Range(0.0, 60.0));
  std::string keystore;
  bool insecure_open_domain = false;
  auto* keystore_opt = app.add_option(
      "--keystore", keystore,
      "secure the launch with this DDS-Security keystore instead of the launch file's "
      "security.keystore (made when missing, unless the file says security.create: false)");
  app.add_flag("--insecure-open-domain", insecure_open_domain,
               "run a secured launch on an OPEN DDS domain: no authentication, access control or "
               "encryption, any participant on the domain can command the thrusters (a WARNING "
               "at every start)")
      ->excludes(keystore_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  uuv::config::LaunchSpec spec;
  try {
    spec = uuv::config::load_launch(file);
  } catch (const uuv::config::ConfigError& e) {
    std::fprintf(stderr, "uuv_launch: %s\n", e.what());
    return 2;
  }
  if (domain >= 0) {
    // The override must reach every service: replace the substituted --domain value.
    for (auto& s : spec.services)
      for (std::size_t i = 0; i + 1 < s.args.size(); ++i)
        if (s.args[i] == "--domain") s.args[i + 1] = std::to_string(domain);
    spec.domain_id = domain;
  }
  if (!keystore.empty()) {
    if (spec.security_mode != uuv::config::SecurityMode::Required) spec.create_keystore = true;
    spec.security_mode = uuv::config::SecurityMode::Required;
    spec.security_dir = std::filesystem::absolute(keystore).lexically_normal().string();
  }
  if (insecure_open_domain) {
    spec.security_mode = uuv::config::SecurityMode::Open;
    spec.security_dir.clear();
  }
  if (spec.security_mode == uuv::config::SecurityMode::Open)
    warn_open_domain(spec, file, insecure_open_domain);
  const std::string keystore_origin =
      keystore.empty() ? file + ":" + std::to_string(spec.security_line) + ": security.keystore"
                       : "--keystore";
  if (spec.security_mode == uuv::config::SecurityMode::Required &&
      !prepare_security(spec, bin_dir, keystore_origin))
    return 1;
  if (pipe(g_sig_pipe) != 0) return 1;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::fprintf(stderr, "[launch] %s: %zu services, domain %d, vehicle %s, %s clock at %g Hz\n",
               file.c_str(), spec.services.size(), spec.domain_id, spec.vehicle_id.c_str(),
               uuv::config::to_string(spec.clock), spec.control_rate_hz);
  Launcher l(spec, bin_dir, grace, max_restarts, restart_delay);
  if (!l.start_all()) {
    l.kill_all();
    return 1;
  }
  return l.run();
}
