#include "uuv/config/yaml_util.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace uuv::config {
namespace {

std::string format_what(const std::string& file, int line, const std::string& key,
                        const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(format_what(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

int line_of(const YAML::Mark& mark) noexcept { return mark.line >= 0 ? mark.line + 1 : 0; }

// ---- Source ---------------------------------------------------------------------------

void Source::record(const std::string& key_path, int line) {
  if (line > 0) lines_.emplace(key_path, line);
}

bool Source::has(const std::string& key_path) const { return lines_.count(key_path) != 0; }

int Source::line(const std::string& key_path) const {
  std::string p = key_path;
  while (true) {
    if (auto it = lines_.find(p); it != lines_.end()) return it->second;
    const auto cut = p.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) break;
    p.erase(cut);
  }
  if (auto it = lines_.find(""); it != lines_.end()) return it->second;
  return 0;
}

void Source::fail(const std::string& key_path, const std::string& message) const {
  throw ConfigError(file_, line(key_path), key_path, message);
}

// ---- Node -----------------------------------------------------------------------------

Node::Node(YAML::Node node, std::shared_ptr<Source> source, std::string path, int line)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)), line_(line) {}

void Node::fail(const std::string& message) const {
  throw ConfigError(source_->file(), line_, path_, message);
}

std::string Node::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string Node::describe() const {
  switch (node_.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return node_.Tag() == "!" ? "the quoted string \"" + node_.Scalar() + "\""
                                : "'" + node_.Scalar() + "'";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing (empty value)";
}

const Node& Node::require_map() const {
  if (!node_.IsMap()) fail("expected a map of keys, got " + describe());
  return *this;
}

const Node& Node::require_keys(std::initializer_list<const char*> allowed) const {
  return require_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

const Node& Node::require_keys(const std::vector<std::string>& allowed) const {
  require_map();
  std::map<std::string, int> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const int key_line = line_of(it->first.Mark());
    if (!it->first.IsScalar())
      throw ConfigError(
          source_->file(), key_line, path_,
          "keys must be plain names, got " + Node(it->first, source_, path_, key_line).describe());
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string msg = "unknown key '" + key + "'";
      std::string best;
      std::size_t best_d = 3;  // suggest only close matches (typos)
      for (const auto& a : allowed) {
        const std::size_t d = edit_distance(key, a);
        if (d < best_d) {
          best_d = d;
          best = a;
        }
      }
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      msg += "; allowed keys: " + join(allowed);
      throw ConfigError(source_->file(), key_line, child_path(key), msg);
    }
    if (auto [pos, inserted] = seen.emplace(key, key_line); !inserted)
      throw ConfigError(source_->file(), key_line, child_path(key),
                        "duplicate key (first given at line " + std::to_string(pos->second) + ")");
  }
  return *this;
}

bool Node::has(const std::string& key) const { return find(key).has_value(); }

std::optional<Node> Node::find(const std::string& key) const {
  require_map();
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      const int key_line = line_of(it->first.Mark());
      Node child(it->second, source_, child_path(key), key_line > 0 ? key_line : line_);
      source_->record(child.path_, child.line_);
      return child;
    }
  }
  return std::nullopt;
}

Node Node::at(const std::string& key) const {
  if (auto child = find(key)) return *child;
  // Reported at the line of the parent map (the key that opens it).
  throw ConfigError(source_->file(), line_, child_path(key), "missing required key");
}

std::vector<std::string> Node::keys() const {
  require_map();
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.IsScalar()) out.push_back(it->first.Scalar());
  return out;
}

std::size_t Node::require_sequence() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describe());
  return node_.size();
}

Node Node::element(std::size_t i) const {
  const std::size_t n = require_sequence();
  if (i >= n)
    fail("list has " + std::to_string(n) + " elements, element " + std::to_string(i) +
         " requested");
  const YAML::Node e = node_[i];
  const int ln = line_of(e.Mark());
  return Node(e, source_, path_ + "[" + std::to_string(i) + "]", ln > 0 ? ln : line_);
}

std::string Node::scalar_text(const std::string& what) const {
  if (!node_.IsScalar()) fail("expected " + what + ", got " + describe());
  return node_.Scalar();
}

double Node::as_double() const {
  const std::string text = scalar_text("a number");
  if (node_.Tag() == "!") fail("expected a number, got " + describe());
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("expected a number, got " + describe());
  }
  if (!std::isfinite(v)) fail("must be a finite number (got '" + text + "')");
  return v;
}

long long Node::as_int() const {
  scalar_text("an integer");
  if (node_.Tag() == "!") fail("expected an integer, got " + describe());
  try {
    return node_.as<long long>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got " + describe());
  }
}

bool Node::as_bool() const {
  scalar_text("true or false");
  if (node_.Tag() == "!") fail("expected true or false, got " + describe());
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got " + describe());
  }
}

std::string Node::as_string() const { return scalar_text("a string"); }

std::vector<double> Node::as_doubles(std::size_t expected_size) const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + describe());
  const std::size_t n = node_.size();
  if (expected_size != 0 && n != expected_size)
    fail("expected a list of " + std::to_string(expected_size) + " numbers, got " +
         std::to_string(n));
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(element(i).as_double());
  return out;
}

double Node::get_double(const std::string& key, double fallback) const {
  if (auto child = find(key)) return child->as_double();
  return fallback;
}

// ---- documents ------------------------------------------------------------------------

namespace {

/// Counts the documents of a text (without building them) and notes where the second one's
/// content starts. parse_text asks for at most two: yaml-cpp 0.7's LoadAll never returns
/// for a stray ',' at block level (e.g. a file that is just ","): each HandleNextDocument
/// yields another empty document without consuming the ',', so LoadAll allocated without
/// end (found by fuzzing, tests/fuzz/regressions/*_yaml/).
class DocumentProbe : public YAML::EventHandler {
 public:
  int documents = 0;
  bool have_second = false;
  YAML::Mark second;  ///< first content (or start) of the second document

  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents == 2) second = m;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    note(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnMapEnd() override {}

 private:
  void note(const YAML::Mark& m) {
    if (documents == 2 && !have_second) {
      second = m;
      have_second = true;
    }
  }
};

}  // namespace

Node parse_text(const std::string& yaml_text, const std::string& name_for_errors) {
  YAML::Node root;
  DocumentProbe probe;
  try {
    std::istringstream in(yaml_text);
    YAML::Parser parser(in);
    for (int i = 0; i < 2 && parser.HandleNextDocument(probe); ++i) {
    }
    if (probe.documents == 1) root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name_for_errors, line_of(e.mark), "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name_for_errors, line_of(e.mark), "", "YAML error: " + e.msg);
  }
  if (probe.documents > 1)
    throw ConfigError(
        name_for_errors, line_of(probe.second), "",
        "expected a single YAML document, found a second one (after '---' or '...', or a "
        "stray ',' at the top level)");
  auto source = std::make_shared<Source>(name_for_errors);
  const int ln = line_of(root.Mark());
  source->record("", ln > 0 ? ln : 1);
  return Node(root, std::move(source), "", ln > 0 ? ln : 1);
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path, 0, "", "cannot open file (it is a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path, 0, "",
                      std::string("cannot open file (") +
                          (err != 0 ? std::strerror(err) : "unknown error") + ")");
  }
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw ConfigError(path, 0, "", "cannot read file");
  return os.str();
}

Node parse_file(const std::string& path) { return parse_text(read_text_file(path), path); }

}  // namespace uuv::config
