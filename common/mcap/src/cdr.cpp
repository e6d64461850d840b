#include "uuv/mcap/cdr.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace uuv::mcap::cdr {

namespace {

struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Decoder {
 public:
  Decoder(const idl::TypeSet& ts, const std::uint8_t* body, std::size_t n, bool little,
          std::vector<Field>& out)
      : ts_(ts), p_(body), n_(n), le_(little), out_(out) {}

  void decode_struct(const idl::Struct& st, const std::string& prefix, int depth) {
    if (depth > 32) throw DecodeError("type nesting too deep");
    for (const auto& m : st.members) {
      const std::string path = prefix.empty() ? m.name : prefix + "." + m.name;
      decode_array(m.type, m.dims, 0, path, depth);
    }
  }

  std::size_t pos() const { return pos_; }

 private:
  void decode_array(const idl::TypeRef& t, const std::vector<std::uint32_t>& dims, std::size_t d,
                    const std::string& path, int depth) {
    if (d == dims.size()) return decode_type(t, path, depth);
    for (std::uint32_t i = 0; i < dims[d]; ++i) {
      if (pos_ > n_) throw DecodeError("out of data");
      decode_array(t, dims, d + 1, path + "[" + std::to_string(i) + "]", depth);
    }
  }

  void decode_type(const idl::TypeRef& t, const std::string& path, int depth) {
    using K = idl::TypeRef::Kind;
    switch (t.kind) {
      case K::Primitive:
        return emit(path, primitive(t.primitive, path));
      case K::String:
        return emit(path, Value{string(t.bound, path)});
      case K::Sequence: {
        const std::uint32_t count = static_cast<std::uint32_t>(uint(4, path));
        if (t.bound && count > t.bound)
          throw DecodeError(path + ": sequence length " + std::to_string(count) +
                            " exceeds bound " + std::to_string(t.bound));
        if (count > n_ - pos_)  // every element takes >= 1 byte
          throw DecodeError(path + ": sequence length " + std::to_string(count) +
                            " exceeds payload");
        for (std::uint32_t i = 0; i < count; ++i)
          decode_type(*t.element, path + "[" + std::to_string(i) + "]", depth + 1);
        return;
      }
      case K::Named: {
        if (const auto* s = ts_.find_struct(t.name)) return decode_struct(*s, path, depth + 1);
        if (const auto* e = ts_.find_enum(t.name)) {
          const auto v = static_cast<std::int64_t>(uint(4, path));
          const std::string n = e->name_of(v);
          if (n.empty()) return emit(path, Value{v});  // unknown enumerator: number
          return emit(path, Value{n});
        }
        if (const auto* td = ts_.find_typedef(t.name)) {
          if (depth > 32) throw DecodeError("typedef nesting too deep");
          return decode_array(td->type, td->dims, 0, path, depth + 1);
        }
        throw DecodeError(path + ": unknown type " + t.name);
      }
    }
  }

  void emit(const std::string& path, Value v) { out_.push_back(Field{path, std::move(v)}); }

  void align(std::size_t a) {
    const std::size_t pad = (a - pos_ % a) % a;
    if (pad > n_ - pos_) throw DecodeError("out of data (alignment padding)");
    pos_ += pad;
  }

  std::uint64_t uint(std::size_t size, const std::string& path) {
    align(size);
    if (size > n_ - pos_)
      throw DecodeError(path + ": out of data at body offset " + std::to_string(pos_));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const std::uint64_t b = p_[pos_ + i];
      v |= le_ ? b << (8 * i) : b << (8 * (size - 1 - i));
    }
    pos_ += size;
    return v;
  }

  static std::int64_t sext(std::uint64_t v, std::size_t size) {
    const unsigned bits = static_cast<unsigned>(size * 8);
    if (bits == 64) return static_cast<std::int64_t>(v);
    const std::uint64_t sign = 1ULL << (bits - 1);
    return static_cast<std::int64_t>((v ^ sign) - sign);
  }

  Value primitive(idl::Primitive p, const std::string& path) {
    using P = idl::Primitive;
    switch (p) {
      case P::Bool: {
        const auto v = uint(1, path);
        if (v > 1) throw DecodeError(path + ": invalid boolean " + std::to_string(v));
        return Value{v == 1};
      }
      case P::Char:
        return Value{std::string(1, static_cast<char>(uint(1, path)))};
      case P::Octet:
      case P::UInt8:
        return Value{uint(1, path)};
      case P::Int8:
        return Value{sext(uint(1, path), 1)};
      case P::UInt16:
        return Value{uint(2, path)};
      case P::Int16:
        return Value{sext(uint(2, path), 2)};
      case P::UInt32:
        return Value{uint(4, path)};
      case P::Int32:
        return Value{sext(uint(4, path), 4)};
      case P::UInt64:
        return Value{uint(8, path)};
      case P::Int64:
        return Value{sext(uint(8, path), 8)};
      case P::Float: {
        const auto bits = static_cast<std::uint32_t>(uint(4, path));
        float f;
        std::memcpy(&f, &bits, 4);
        return Value{static_cast<double>(f)};
      }
      case P::Double: {
        const auto bits = uint(8, path);
        double d;
        std::memcpy(&d, &bits, 8);
        return Value{d};
      }
    }
    throw DecodeError(path + ": bad primitive");
  }

  std::string string(std::uint32_t bound, const std::string& path) {
    const auto len = uint(4, path);  // includes the terminating NUL
    if (len > n_ - pos_)
      throw DecodeError(path + ": string length " + std::to_string(len) + " exceeds payload");
    if (len == 0) return {};  // tolerated (some writers emit 0 for empty)
    if (p_[pos_ + len - 1] != 0) throw DecodeError(path + ": string not NUL-terminated");
    std::string s(reinterpret_cast<const char*>(p_ + pos_), static_cast<std::size_t>(len - 1));
    if (bound && s.size() > bound)
      throw DecodeError(path + ": string length " + std::to_string(s.size()) + " exceeds bound " +
                        std::to_string(bound));
    pos_ += static_cast<std::size_t>(len);
    return s;
  }

  const idl::TypeSet& ts_;
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool le_;
  std::vector<Field>& out_;
};

}  // namespace

DecodeResult decode(const idl::TypeSet& types, const std::string& type_name,
                    const std::uint8_t* data, std::size_t size) {
  DecodeResult r;
  const idl::Struct* st = types.find_struct(type_name);
  if (!st) {
    r.error = "unknown struct type '" + type_name + "'";
    return r;
  }
  if (size < 4) {
    r.error = "payload shorter than the 4-byte encapsulation header";
    return r;
  }
  if (data[0] != 0 || data[1] > 1) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "unsupported encapsulation 0x%02x%02x (only CDR_BE/CDR_LE)",
                  data[0], data[1]);
    r.error = buf;
    return r;
  }
  try {
    Decoder d(types, data + 4, size - 4, data[1] == 1, r.fields);
    d.decode_struct(*st, "", 0);
  } catch (const DecodeError& e) {
    r.error = e.what();
    r.fields.clear();
    return r;
  }
  r.ok = true;
  return r;
}

std::string to_string(const Value& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(std::uint64_t u) const { return std::to_string(u); }
    std::string operator()(double d) const {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", d);
      return buf;
    }
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(V{}, v);
}

}  // namespace uuv::mcap::cdr
