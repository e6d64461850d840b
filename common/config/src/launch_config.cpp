#include "uuv/config/launch_config.hpp"

#include <charconv>
#include <filesystem>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

namespace uuv::config {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Shortest text that reads back as exactly `v` ("100", "0.1", "250.5").
std::string exact_num(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  if (res.ec != std::errc()) return num(v);
  return std::string(buf, res.ptr);
}

bool is_id_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

bool is_env_name(const std::string& s) {
  if (s.empty()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool alpha = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (!(alpha || (digit && i > 0))) return false;
  }
  return true;
}

bool has_space(const std::string& s) {
  for (char c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') return true;
  return false;
}

/// "a/b/" -> "a/b": an absolute, normalised directory without a trailing separator.
fs::path normal_dir(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

/// An existing file given relative to `base` (or absolute), as an absolute path.
std::string resolve_file(const Node& n, const fs::path& base) {
  const std::string given = n.as_string();
  if (given.empty()) n.fail("must not be empty (a file path)");
  const fs::path p = (base / fs::path(given)).lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  const std::string from =
      fs::path(given).is_absolute()
          ? ""
          : " (resolved from '" + given + "' relative to " + base.string() + ")";
  if (!fs::exists(st)) n.fail("file not found: " + p.string() + from);
  if (fs::is_directory(st)) n.fail("is a directory, expected a file: " + p.string() + from);
  return p.string();
}

/// Values that ${NAME} stands for; `mission` is absent in a launch without one.
struct Variables {
  std::vector<std::pair<std::string, std::optional<std::string>>> values;

  std::string names() const {
    std::string out;
    for (const auto& v : values) out += (out.empty() ? "" : ", ") + v.first;
    return out;
  }

  std::string substitute(const Node& where, const std::string& text) const {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      if (c != '$' || i + 1 >= text.size()) {
        out += c;
        continue;
      }
      if (text[i + 1] == '$') {  // "$$" -> "$"
        out += '$';
        ++i;
        continue;
      }
      if (text[i + 1] != '{') {
        out += c;
        continue;
      }
      const std::size_t close = text.find('}', i + 2);
      if (close == std::string::npos)
        where.fail("unterminated '${' in '" + text + "' (write $$ for a literal $)");
      const std::string name = text.substr(i + 2, close - i - 2);
      bool found = false;
      for (const auto& [key, value] : values) {
        if (key != name) continue;
        if (!value) where.fail("${" + name + "} is used but this launch file has no " + name);
        out += *value;
        found = true;
        break;
      }
      if (!found) where.fail("unknown variable '${" + name + "}'; known: " + names());
      i = close;
    }
    return out;
  }
};

ServiceSpec read_service(const Node& s, const Variables& vars) {
  s.require_keys({"name", "exec", "args", "required", "ownership_strength", "restart"});
  ServiceSpec out;
  out.line = s.line();

  const Node name = s.at("name");
  out.name = name.as_string();
  if (out.name.empty()) name.fail("must not be empty");
  for (char c : out.name)
    if (!is_id_char(c))
      name.fail("must consist of letters, digits, '_' and '-' (got '" + out.name + "')");

  const Node exec = s.at("exec");
  out.exec = exec.as_string();
  if (out.exec.empty()) exec.fail("must not be empty (a program name)");
  if (has_space(out.exec))
    exec.fail("must be a program name or path without spaces, got '" + out.exec +
              "'; put arguments in args");

  if (auto args = s.find("args")) {
    const std::size_t n = args->require_sequence();
    out.args.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Node a = args->element(i);
      out.args.push_back(vars.substitute(a, a.as_string()));
    }
  }
  if (auto req = s.find("required")) out.required = req->as_bool();
  if (auto st = s.find("ownership_strength")) {
    out.ownership_strength = st->as_int();
    if (out.ownership_strength < 0 || out.ownership_strength > 1000000)
      st->fail("must be in 0..1000000 (got " + std::to_string(out.ownership_strength) + ")");
  }
  if (auto rs = s.find("restart")) out.restart = rs->as_bool();
  return out;
}

}  // namespace

const char* to_string(Clock clock) noexcept {
  switch (clock) {
    case Clock::Realtime:
      return "realtime";
    case Clock::Lockstep:
      return "lockstep";
  }
  return "?";
}

const ServiceSpec* LaunchSpec::find_service(const std::string& name) const noexcept {
  for (const auto& s : services)
    if (s.name == name) return &s;
  return nullptr;
}

LaunchSpec read_launch(const Node& root, const std::string& base_dir) {
  root.require_keys({"domain_id", "vehicle_id", "vehicle", "profiles", "mission", "clock",
                     "control_rate_hz", "stop_when", "env", "security", "services"});
  LaunchSpec spec;
  spec.file = root.file();
  const fs::path base = normal_dir(base_dir.empty() ? fs::path(".") : fs::path(base_dir));
  spec.launch_dir = base.string();

  {
    const Node n = root.at("domain_id");
    const long long id = n.as_int();
    if (id < 0 || id > kMaxDomainId)
      n.fail("must be in 0.." + std::to_string(kMaxDomainId) + " (got " + std::to_string(id) + ")");
    spec.domain_id = static_cast<int>(id);
  }
  {
    const Node n = root.at("vehicle_id");
    spec.vehicle_id = n.as_string();
    if (spec.vehicle_id.empty() || spec.vehicle_id.size() > kMaxVehicleIdLength)
      n.fail("must be 1.." + std::to_string(kMaxVehicleIdLength) + " characters long (got " +
             std::to_string(spec.vehicle_id.size()) + ")");
    for (char c : spec.vehicle_id)
      if (!is_id_char(c))
        n.fail("must consist of letters, digits, '_' and '-' (got '" + spec.vehicle_id + "')");
  }

  spec.vehicle_file = resolve_file(root.at("vehicle"), base);
  spec.profiles_file = resolve_file(root.at("profiles"), base);
  if (auto m = root.find("mission")) spec.mission_file = resolve_file(*m, base);
  if (auto sec = root.find("security")) {
    const std::string dir = sec->as_string();
    if (dir.empty()) sec->fail("must name a keystore directory (uuv_keys init DIR)");
    spec.security_dir =
        (fs::path(dir).is_absolute() ? fs::path(dir) : base / dir).lexically_normal().string();
  }

  spec.clock = root.at("clock").as_enum<Clock>(
      {{"realtime", Clock::Realtime}, {"lockstep", Clock::Lockstep}});

  {
    const Node n = root.at("control_rate_hz");
    spec.control_rate_hz = n.as_double();
    if (!(spec.control_rate_hz > 0 && spec.control_rate_hz <= kMaxControlRateHz))
      n.fail("must be in (0, " + num(kMaxControlRateHz) + "] (got " + num(spec.control_rate_hz) +
             ")");
  }

  Variables vars;
  vars.values = {
      {"vehicle", spec.vehicle_file},
      {"profiles", spec.profiles_file},
      {"mission",
       spec.mission_file.empty() ? std::nullopt : std::optional<std::string>(spec.mission_file)},
      {"domain_id", std::to_string(spec.domain_id)},
      {"vehicle_id", spec.vehicle_id},
      {"clock", to_string(spec.clock)},
      {"control_rate_hz", exact_num(spec.control_rate_hz)},
      {"launch_dir", spec.launch_dir},
  };

  if (auto env = root.find("env")) {
    env->require_keys(env->keys());  // a map of plain, unique keys
    for (const auto& key : env->keys()) {
      const Node v = *env->find(key);
      if (!is_env_name(key))
        v.fail("not a valid environment variable name (use [A-Za-z_][A-Za-z0-9_]*)");
      spec.env[key] = vars.substitute(v, v.as_string());
    }
  }

  const Node services = root.at("services");
  const std::size_t n = services.require_sequence();
  if (n == 0) services.fail("a launch needs at least one service");
  std::map<std::string, int> first_line;
  for (std::size_t i = 0; i < n; ++i) {
    const Node s = services.element(i);
    ServiceSpec svc = read_service(s, vars);
    if (auto [pos, inserted] = first_line.emplace(svc.name, s.at("name").line()); !inserted)
      s.at("name").fail("duplicate service name '" + svc.name + "' (first given at line " +
                        std::to_string(pos->second) + ")");
    spec.services.push_back(std::move(svc));
  }

  if (auto sw = root.find("stop_when")) {
    spec.stop_when = sw->as_string();
    if (!spec.find_service(spec.stop_when)) {
      std::string names;
      for (const auto& s : spec.services) names += (names.empty() ? "" : ", ") + s.name;
      sw->fail("names no service: '" + spec.stop_when + "' (services: " + names + ")");
    }
  }
  return spec;
}

LaunchSpec parse_launch(const std::string& yaml_text, const std::string& name_for_errors,
                        const std::string& base_dir) {
  return read_launch(parse_text(yaml_text, name_for_errors), base_dir);
}

LaunchSpec load_launch(const std::string& path) {
  const Node root = parse_file(path);
  return read_launch(root, fs::absolute(fs::path(path)).parent_path().string());
}

}  // namespace uuv::config
