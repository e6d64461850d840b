// uuv::mcap::idl — parser for the OMG IDL subset used by the stack's messages,
// and the self-contained schema text for the MCAP `omgidl` schema encoding.
//
// Supported: module nesting, struct (members in order; forward declarations),
// enum (implicit 0..N-1 or @value(n)), typedef (with array declarators),
// string, string<N>, sequence<T> / sequence<T,N>, arrays T name[N][M],
// boolean, octet, char, int8..int64, uint8..uint64, short, long, long long,
// unsigned short/long/long long, float, double; annotations (@key recorded,
// others skipped, incl. arguments); // and /* */ comments; lines starting
// with '#' are ignored by the parser (use self_contained_idl() to resolve
// #include first). Not supported (clear error): union, const, wchar/wstring,
// long double, fixed, any, bitset/bitmask, map.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace uuv::mcap::idl {

enum class Primitive {
  Bool,
  Octet,
  Char,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float,
  Double
};

struct TypeRef {
  enum class Kind { Primitive, String, Sequence, Named };
  Kind kind = Kind::Primitive;
  Primitive primitive = Primitive::Int32;
  std::uint32_t bound = 0;           // String / Sequence: max length, 0 = unbounded
  std::string name;                  // Named: fully scoped ("uuv::msg::VehicleId")
  std::shared_ptr<TypeRef> element;  // Sequence element type
};

struct Member {
  std::string name;
  TypeRef type;
  std::vector<std::uint32_t> dims;  // array dimensions, outermost first
  bool key = false;                 // @key
};

struct Struct {
  std::string name;  // fully scoped
  std::vector<Member> members;
};

struct Enum {
  std::string name;
  std::vector<std::pair<std::string, std::int64_t>> enumerators;  // in declaration order
  std::string name_of(std::int64_t value) const;                  // "" if none
};

struct Typedef {
  std::string name;
  TypeRef type;
  std::vector<std::uint32_t> dims;
};

/// A set of parsed types; parse() may be called for several texts (types
/// are shared; redefinition of an identical name is an error).
class TypeSet {
 public:
  /// Returns false and sets *error ("line L: ...") on a syntax/semantic error.
  bool parse(const std::string& text, std::string* error = nullptr);

  const Struct* find_struct(const std::string& scoped_name) const;
  const Enum* find_enum(const std::string& scoped_name) const;
  const Typedef* find_typedef(const std::string& scoped_name) const;
  /// Structs in definition order (the last one of a message file is its top type).
  const std::vector<std::string>& struct_names() const { return struct_order_; }

  // used by the parser
  std::map<std::string, Struct> structs;
  std::map<std::string, Enum> enums;
  std::map<std::string, Typedef> typedefs;
  std::vector<std::string> struct_order_;
};

/// Reads `file` in `idl_dir`, recursively inlines `#include "x.idl"` / <x.idl>
/// (resolved relative to idl_dir, each file at most once = include-guard
/// semantics), and drops every preprocessor line (#ifndef/#define/#endif/
/// #pragma/...). Comments are kept. Throws std::runtime_error if a file is missing.
std::string self_contained_idl(const std::string& idl_dir, const std::string& file);

/// Fully scoped name of the last struct defined in `idl_text` ("" if none or on parse error).
std::string top_level_type(const std::string& idl_text);

}  // namespace uuv::mcap::idl
