#include "uuv/mcap/idl.hpp"

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace uuv::mcap::idl {

std::string Enum::name_of(std::int64_t value) const {
  for (const auto& [n, v] : enumerators)
    if (v == value) return n;
  return {};
}

const Struct* TypeSet::find_struct(const std::string& n) const {
  const std::string k = n.rfind("::", 0) == 0 ? n.substr(2) : n;
  auto it = structs.find(k);
  return it == structs.end() ? nullptr : &it->second;
}
const Enum* TypeSet::find_enum(const std::string& n) const {
  auto it = enums.find(n);
  return it == enums.end() ? nullptr : &it->second;
}
const Typedef* TypeSet::find_typedef(const std::string& n) const {
  auto it = typedefs.find(n);
  return it == typedefs.end() ? nullptr : &it->second;
}

namespace {

struct Token {
  enum Kind { Ident, Number, Punct, String, End } kind;
  std::string text;
  int line;
};

struct SyntaxError : std::runtime_error {
  SyntaxError(int line, const std::string& m)
      : std::runtime_error("line " + std::to_string(line) + ": " + m) {}
};

std::vector<Token> lex(const std::string& s) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  bool line_start = true;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#' && line_start) {  // preprocessor line: ignored
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      i += 2;
      while (i + 1 < s.size() && !(s[i] == '*' && s[i + 1] == '/')) {
        if (s[i] == '\n') ++line;
        ++i;
      }
      if (i + 1 >= s.size()) throw SyntaxError(line, "unterminated comment");
      i += 2;
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      out.push_back({Token::Ident, s.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
      out.push_back({Token::Number, s.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < s.size() && s[j] != '"') {
        if (s[j] == '\\') ++j;
        if (j < s.size() && s[j] == '\n') ++line;
        ++j;
      }
      if (j >= s.size()) throw SyntaxError(line, "unterminated string literal");
      out.push_back({Token::String, s.substr(i + 1, j - i - 1), line});
      i = j + 1;
      continue;
    }
    if (c == ':' && i + 1 < s.size() && s[i + 1] == ':') {
      out.push_back({Token::Punct, "::", line});
      i += 2;
      continue;
    }
    if (std::string("{};,<>[]()=@:-+").find(c) != std::string::npos) {
      out.push_back({Token::Punct, std::string(1, c), line});
      ++i;
      continue;
    }
    throw SyntaxError(line, std::string("unexpected character '") + c + "'");
  }
  out.push_back({Token::End, "", line});
  return out;
}

class Parser {
 public:
  Parser(std::vector<Token> toks, TypeSet& ts) : t_(std::move(toks)), ts_(ts) {}

  void run() {
    while (peek().kind != Token::End) definition();
  }

 private:
  struct Annotations {
    bool key = false;
    bool has_value = false;
    std::int64_t value = 0;
  };

  const Token& peek(std::size_t k = 0) const { return t_[std::min(p_ + k, t_.size() - 1)]; }
  const Token& next() {
    const Token& tk = t_[p_];
    if (p_ + 1 < t_.size()) ++p_;
    return tk;
  }
  bool is(const char* s) const { return peek().kind != Token::String && peek().text == s; }
  bool accept(const char* s) {
    if (is(s)) {
      next();
      return true;
    }
    return false;
  }
  void expect(const char* s) {
    if (!accept(s)) err(std::string("expected '") + s + "', got '" + peek().text + "'");
  }
  [[noreturn]] void err(const std::string& m) const { throw SyntaxError(peek().line, m); }
  std::string ident() {
    if (peek().kind != Token::Ident) err("expected identifier, got '" + peek().text + "'");
    return next().text;
  }
  std::uint64_t number() {
    std::int64_t sign = 1;
    if (accept("-")) sign = -1;
    if (peek().kind != Token::Number) err("expected integer literal, got '" + peek().text + "'");
    const std::string s = next().text;
    try {
      std::size_t used = 0;
      const unsigned long long v = std::stoull(s, &used, 0);
      if (used != s.size()) err("bad integer literal '" + s + "'");
      return static_cast<std::uint64_t>(sign * static_cast<std::int64_t>(v));
    } catch (const std::logic_error&) {
      err("bad integer literal '" + s + "'");
    }
  }
  std::uint32_t positive_u32() {
    if (peek().kind == Token::Ident)
      err("named constants are not supported ('" + peek().text + "')");
    const std::uint64_t v = number();
    if (v == 0 || v > 0xFFFFFFFFULL) err("bound/dimension out of range");
    return static_cast<std::uint32_t>(v);
  }

  Annotations annotations() {
    Annotations a;
    while (accept("@")) {
      std::string name = ident();
      while (accept("::")) name = ident();
      std::string arg;
      if (accept("(")) {
        int depth = 1;
        while (depth > 0) {
          if (peek().kind == Token::End) err("unterminated annotation arguments");
          const Token& tk = next();
          if (tk.kind == Token::Punct && tk.text == "(")
            ++depth;
          else if (tk.kind == Token::Punct && tk.text == ")")
            --depth;
          if (depth > 0) arg += tk.text;
        }
      }
      if (name == "key") a.key = arg.empty() || arg == "TRUE" || arg == "true";
      if (name == "value") {
        try {
          a.value = std::stoll(arg, nullptr, 0);
          a.has_value = true;
        } catch (const std::logic_error&) {
          err("bad @value argument");
        }
      }
    }
    return a;
  }

  std::string scoped(const std::string& n) const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s + n;
  }

  bool defined(const std::string& full) const {
    return ts_.structs.count(full) || ts_.enums.count(full) || ts_.typedefs.count(full) ||
           forward_.count(full);
  }

  std::string resolve(const std::string& name, bool absolute) const {
    if (absolute) {
      if (defined(name)) return name;
    } else {
      for (std::size_t k = scope_.size() + 1; k-- > 0;) {
        std::string pre;
        for (std::size_t i = 0; i < k; ++i) pre += scope_[i] + "::";
        if (defined(pre + name)) return pre + name;
      }
    }
    err("unknown type '" + name + "'");
  }

  void check_new(const std::string& full) {
    if (ts_.structs.count(full) || ts_.enums.count(full) || ts_.typedefs.count(full))
      err("redefinition of '" + full + "'");
  }

  TypeRef type_spec() {
    TypeRef t;
    auto prim = [&](Primitive p) {
      t.kind = TypeRef::Kind::Primitive;
      t.primitive = p;
      return t;
    };
    if (peek().kind != Token::Ident && !is("::")) err("expected a type, got '" + peek().text + "'");
    if (accept("unsigned")) {
      if (accept("short")) return prim(Primitive::UInt16);
      if (accept("long")) return accept("long") ? prim(Primitive::UInt64) : prim(Primitive::UInt32);
      err("expected short/long after unsigned");
    }
    if (accept("long")) {
      if (accept("long")) return prim(Primitive::Int64);
      if (is("double")) err("long double is not supported");
      return prim(Primitive::Int32);
    }
    static const std::map<std::string, Primitive> kBasic = {
        {"boolean", Primitive::Bool},  {"octet", Primitive::Octet},   {"char", Primitive::Char},
        {"int8", Primitive::Int8},     {"uint8", Primitive::UInt8},   {"int16", Primitive::Int16},
        {"uint16", Primitive::UInt16}, {"int32", Primitive::Int32},   {"uint32", Primitive::UInt32},
        {"int64", Primitive::Int64},   {"uint64", Primitive::UInt64}, {"float", Primitive::Float},
        {"double", Primitive::Double}, {"short", Primitive::Int16}};
    if (peek().kind == Token::Ident) {
      auto it = kBasic.find(peek().text);
      if (it != kBasic.end()) {
        next();
        return prim(it->second);
      }
      static const std::set<std::string> kUnsupported = {"wchar", "wstring", "fixed",  "any",
                                                         "map",   "union",   "bitset", "bitmask"};
      if (kUnsupported.count(peek().text)) err("unsupported IDL type '" + peek().text + "'");
    }
    if (accept("string")) {
      t.kind = TypeRef::Kind::String;
      if (accept("<")) {
        t.bound = positive_u32();
        expect(">");
      }
      return t;
    }
    if (accept("sequence")) {
      expect("<");
      t.kind = TypeRef::Kind::Sequence;
      t.element = std::make_shared<TypeRef>(type_spec());
      if (accept(",")) t.bound = positive_u32();
      expect(">");
      return t;
    }
    const bool absolute = accept("::");
    std::string name = ident();
    while (accept("::")) name += "::" + ident();
    t.kind = TypeRef::Kind::Named;
    t.name = resolve(name, absolute);
    return t;
  }

  std::vector<std::uint32_t> dims() {
    std::vector<std::uint32_t> d;
    while (accept("[")) {
      d.push_back(positive_u32());
      expect("]");
    }
    return d;
  }

  void definition() {
    const Annotations ann = annotations();
    (void)ann;
    if (accept(";")) return;
    if (accept("module")) {
      scope_.push_back(ident());
      expect("{");
      while (!is("}")) {
        if (peek().kind == Token::End) err("unterminated module");
        definition();
      }
      expect("}");
      accept(";");
      scope_.pop_back();
      return;
    }
    if (accept("struct")) return struct_def();
    if (accept("enum")) return enum_def();
    if (accept("typedef")) {
      Typedef td;
      td.type = type_spec();
      const std::string n = ident();
      td.dims = dims();
      td.name = scoped(n);
      check_new(td.name);
      expect(";");
      ts_.typedefs[td.name] = std::move(td);
      return;
    }
    if (peek().kind == Token::Ident &&
        (peek().text == "union" || peek().text == "const" || peek().text == "interface" ||
         peek().text == "bitmask" || peek().text == "bitset" || peek().text == "exception"))
      err("unsupported IDL construct '" + peek().text + "'");
    err("unexpected '" + peek().text + "'");
  }

  void struct_def() {
    Struct st;
    const std::string n = ident();
    st.name = scoped(n);
    if (accept(";")) {  // forward declaration
      forward_.insert(st.name);
      return;
    }
    if (accept(":")) err("struct inheritance is not supported");
    check_new(st.name);
    expect("{");
    std::set<std::string> names;
    while (!accept("}")) {
      if (peek().kind == Token::End) err("unterminated struct");
      const Annotations a = annotations();
      const TypeRef t = type_spec();
      do {
        Member m;
        m.type = t;
        m.key = a.key;
        m.name = ident();
        m.dims = dims();
        if (!names.insert(m.name).second) err("duplicate member '" + m.name + "'");
        if (m.type.kind == TypeRef::Kind::Named && m.type.name == st.name && m.dims.empty())
          err("struct '" + st.name + "' contains itself");
        st.members.push_back(std::move(m));
      } while (accept(","));
      expect(";");
    }
    expect(";");
    forward_.erase(st.name);
    ts_.struct_order_.push_back(st.name);
    ts_.structs[st.name] = std::move(st);
  }

  void enum_def() {
    Enum e;
    e.name = scoped(ident());
    check_new(e.name);
    expect("{");
    std::int64_t v = 0;
    do {
      if (is("}")) break;  // tolerate trailing comma
      const Annotations a = annotations();
      if (a.has_value) v = a.value;
      const std::string n = ident();
      // enumerators live in the enclosing scope (so they must be unique there)
      e.enumerators.emplace_back(n, v++);
    } while (accept(","));
    expect("}");
    expect(";");
    if (e.enumerators.empty()) err("empty enum");
    ts_.enums[e.name] = std::move(e);
  }

  std::vector<Token> t_;
  std::size_t p_ = 0;
  TypeSet& ts_;
  std::vector<std::string> scope_;
  std::set<std::string> forward_;
};

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read IDL file " + path);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

void inline_file(const std::string& dir, const std::string& file, std::set<std::string>& seen,
                 std::string& out, int depth) {
  if (depth > 32) throw std::runtime_error("#include nesting too deep at " + file);
  if (!seen.insert(file).second) return;  // include-guard semantics
  const std::string text = read_file(dir + "/" + file);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::size_t k = line.find_first_not_of(" \t");
    if (k != std::string::npos && line[k] == '#') {
      std::size_t d = line.find_first_not_of(" \t", k + 1);
      if (d != std::string::npos && line.compare(d, 7, "include") == 0) {
        const std::size_t a = line.find_first_of("\"<", d + 7);
        const std::size_t b = a == std::string::npos ? a : line.find_first_of("\">", a + 1);
        if (a == std::string::npos || b == std::string::npos)
          throw std::runtime_error("malformed #include in " + file + ": " + line);
        inline_file(dir, line.substr(a + 1, b - a - 1), seen, out, depth + 1);
      }
      continue;  // every preprocessor directive is dropped
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out += line;
    out += '\n';
  }
}

}  // namespace

bool TypeSet::parse(const std::string& text, std::string* error) {
  TypeSet copy = *this;  // all-or-nothing
  try {
    Parser p(lex(text), copy);
    p.run();
  } catch (const std::runtime_error& e) {
    if (error) *error = e.what();
    return false;
  }
  *this = std::move(copy);
  return true;
}

std::string self_contained_idl(const std::string& idl_dir, const std::string& file) {
  std::set<std::string> seen;
  std::string out;
  inline_file(idl_dir, file, seen, out, 0);
  return out;
}

std::string top_level_type(const std::string& idl_text) {
  TypeSet ts;
  if (!ts.parse(idl_text) || ts.struct_names().empty()) return {};
  return ts.struct_names().back();
}

}  // namespace uuv::mcap::idl
