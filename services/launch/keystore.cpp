#include "keystore.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "uuv/config/yaml_util.hpp"

namespace uuv::launch {
namespace {

namespace fs = std::filesystem;

struct Run {
  int exit_code = -1;  ///< -1: could not be started or killed by a signal
  std::string output;  ///< stdout and stderr
};

/// Runs `exe args...` and collects its output (uuv_keys prints a line per step).
Run run(const std::string& exe, const std::vector<std::string>& args) {
  Run r;
  int pipefd[2];
  if (pipe(pipefd) != 0) {
    r.output = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    r.output = std::string("fork: ") + std::strerror(errno);
    close(pipefd[0]);
    close(pipefd[1]);
    return r;
  }
  if (pid == 0) {
    dup2(pipefd[1], STDOUT_FILENO);
    dup2(pipefd[1], STDERR_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(exe.c_str(), argv.data());
    std::fprintf(stderr, "cannot start '%s': %s\n", exe.c_str(), std::strerror(errno));
    _exit(127);
  }
  close(pipefd[1]);
  char buf[4096];
  for (;;) {
    const ssize_t n = read(pipefd[0], buf, sizeof buf);
    if (n > 0) {
      r.output.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  close(pipefd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r;
}

std::string command_text(const std::string& exe, const std::vector<std::string>& args) {
  std::string out = fs::path(exe).filename().string();
  for (const auto& a : args) out += " " + a;
  return out;
}

/// The service names of the keystore's policy (KEYSTORE/policy.yaml, copied by uuv_keys init).
std::set<std::string> policy_services(const std::string& keystore) {
  const config::Node root = config::parse_file((fs::path(keystore) / "policy.yaml").string());
  std::set<std::string> names;
  for (const auto& name : root.at("services").keys()) names.insert(name);
  return names;
}

}  // namespace

KeystoreReport prepare_keystore(const config::LaunchSpec& spec, const std::string& keys_exe,
                                const std::string& origin) {
  KeystoreReport rep;
  const std::string where = origin + ": ";
  const std::string& ks = spec.security_dir;
  const auto step = [&](const std::vector<std::string>& args) {
    const Run r = run(keys_exe, args);
    const std::string cmd = command_text(keys_exe, args);
    if (r.exit_code != 0) {
      rep.error =
          where + ks + ": `" + cmd + "` failed (" +
          (r.exit_code < 0 ? std::string("did not run") : "exit " + std::to_string(r.exit_code)) +
          "): " + r.output;
      return false;
    }
    rep.log.push_back(cmd + ": ok");
    return true;
  };

  std::error_code ec;
  if (fs::exists(ks, ec) && !fs::is_directory(ks, ec)) {
    rep.error = where + ks + " is not a directory (a keystore is one: uuv_keys init DIR)";
    return rep;
  }
  const bool is_keystore = fs::exists(fs::path(ks) / "governance.p7s", ec);
  if (!is_keystore) {
    if (!spec.create_keystore) {
      rep.error = where + ks +
                  " is not a keystore (no governance.p7s) and security.create is false: make it "
                  "with `uuv_keys init " +
                  ks + "` and `uuv_keys add " + ks + " --all`";
      return rep;
    }
    rep.log.push_back("no keystore at " + ks +
                      ": making one (two CAs, signed governance, an "
                      "identity per service of the policy)");
    if (!step({"init", ks}) || !step({"add", ks, "--all"})) return rep;
  }

  std::set<std::string> granted;
  try {
    granted = policy_services(ks);
  } catch (const config::ConfigError& e) {
    rep.error = where + ks + ": its policy cannot be read: " + e.what();
    return rep;
  }
  std::vector<std::string> to_check;
  std::vector<std::string> to_issue;
  for (const auto& s : spec.services) {
    if (granted.count(s.name) == 0) {
      rep.without_identity.push_back(s.name);
      continue;
    }
    to_check.push_back(s.name);
    if (!fs::exists(fs::path(ks) / "enclaves" / s.name / "cert.pem", ec))
      to_issue.push_back(s.name);
  }
  if (!to_issue.empty() && spec.create_keystore) {
    std::vector<std::string> args = {"add", ks};
    args.insert(args.end(), to_issue.begin(), to_issue.end());
    if (!step(args)) return rep;
  }
  std::vector<std::string> args = {"check", ks};
  args.insert(args.end(), to_check.begin(), to_check.end());
  step(args);
  return rep;
}

}  // namespace uuv::launch
