#include "uuv/vehicle/line_protocol.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace uuv::vehicle::proto {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// Next comma-separated field of `rest` (consumed); false when none is left.
bool next_field(std::string_view& rest, std::string_view& field, bool& more) {
  if (!more) return false;
  const auto comma = rest.find(',');
  if (comma == std::string_view::npos) {
    field = rest;
    rest = {};
    more = false;
  } else {
    field = rest.substr(0, comma);
    rest = rest.substr(comma + 1);
  }
  return true;
}

bool parse_u32(std::string_view s, std::uint32_t& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// Finite decimal number (strtod on a bounded copy: from_chars<double> is not available in
/// every libstdc++ this builds with).
bool parse_double(std::string_view s, double& v) {
  if (s.empty() || s.size() >= 40) return false;
  char tmp[40];
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return false;
    tmp[i] = c;
  }
  tmp[s.size()] = '\0';
  char* end = nullptr;
  v = std::strtod(tmp, &end);
  return end == tmp + s.size() && std::isfinite(v);
}

}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kNoStart:
      return "no '$' start";
    case Status::kNoChecksum:
      return "no '*HH' checksum";
    case Status::kBadChecksum:
      return "checksum mismatch";
    case Status::kTooLong:
      return "sentence too long";
    case Status::kWrongType:
      return "unexpected sentence type";
    case Status::kBadField:
      return "bad field";
  }
  return "?";
}

std::uint8_t checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (const char c : body) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(c));
  return x;
}

Status unframe(std::string_view line, std::string_view& body) {
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() + 1 > kMaxSentence) return Status::kTooLong;
  if (line.empty() || line.front() != '$') return Status::kNoStart;
  const auto star = line.rfind('*');
  if (star == std::string_view::npos || star + 3 != line.size()) return Status::kNoChecksum;
  const int hi = hex_digit(line[star + 1]), lo = hex_digit(line[star + 2]);
  if (hi < 0 || lo < 0) return Status::kNoChecksum;
  const std::string_view b = line.substr(1, star - 1);
  for (const char c : b) {
    if (c < 0x20 || c > 0x7E || c == '$' || c == '*') return Status::kBadField;
  }
  if (checksum(b) != static_cast<std::uint8_t>(hi * 16 + lo)) return Status::kBadChecksum;
  body = b;
  return Status::kOk;
}

std::size_t frame(std::string_view body, char* buf, std::size_t cap) {
  const std::size_t n = body.size() + 5;  // '$' body '*' H H '\n'
  if (n > cap || n > kMaxSentence) return 0;
  static constexpr char kHex[] = "0123456789ABCDEF";
  const std::uint8_t c = checksum(body);
  buf[0] = '$';
  for (std::size_t i = 0; i < body.size(); ++i) buf[1 + i] = body[i];
  buf[body.size() + 1] = '*';
  buf[body.size() + 2] = kHex[c >> 4];
  buf[body.size() + 3] = kHex[c & 0xF];
  buf[body.size() + 4] = '\n';
  return n;
}

std::string frame(std::string_view body) {
  char buf[kMaxSentence];
  const std::size_t n = frame(body, buf, sizeof buf);
  return std::string(buf, n);
}

std::string encode_pressure(const PressureReading& r) {
  char body[96];
  const int n = std::snprintf(body, sizeof body, "PRS,%u,%.1f,%.2f", static_cast<unsigned>(r.t_ms),
                              r.pressure_pa, r.temp_c);
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof body) return {};
  return frame(std::string_view(body, static_cast<std::size_t>(n)));
}

Status decode_pressure(std::string_view line, PressureReading& out) {
  std::string_view body;
  if (const Status s = unframe(line, body); s != Status::kOk) return s;
  std::string_view f;
  bool more = true;
  if (!next_field(body, f, more) || f != "PRS") return Status::kWrongType;
  PressureReading r;
  if (!next_field(body, f, more) || !parse_u32(f, r.t_ms)) return Status::kBadField;
  if (!next_field(body, f, more) || !parse_double(f, r.pressure_pa)) return Status::kBadField;
  if (!next_field(body, f, more) || !parse_double(f, r.temp_c)) return Status::kBadField;
  if (more) return Status::kBadField;  // extra fields
  out = r;
  return Status::kOk;
}

std::size_t encode_pwm(const PwmFrame& f, char* buf, std::size_t cap) {
  if (f.count == 0 || f.count > kMaxPwmChannels) return 0;
  char body[kMaxSentence];
  int n = std::snprintf(body, sizeof body, "PWM,%u", static_cast<unsigned>(f.seq));
  for (std::size_t i = 0; i < f.count && n > 0 && static_cast<std::size_t>(n) < sizeof body; ++i) {
    n += std::snprintf(body + n, sizeof body - static_cast<std::size_t>(n), ",%u",
                       static_cast<unsigned>(f.pulse_us[i]));
  }
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof body) return 0;
  return frame(std::string_view(body, static_cast<std::size_t>(n)), buf, cap);
}

std::string encode_pwm(const PwmFrame& f) {
  char buf[kMaxSentence];
  return std::string(buf, encode_pwm(f, buf, sizeof buf));
}

Status decode_pwm(std::string_view line, PwmFrame& out) {
  std::string_view body;
  if (const Status s = unframe(line, body); s != Status::kOk) return s;
  std::string_view f;
  bool more = true;
  if (!next_field(body, f, more) || f != "PWM") return Status::kWrongType;
  PwmFrame r;
  if (!next_field(body, f, more) || !parse_u32(f, r.seq)) return Status::kBadField;
  while (next_field(body, f, more)) {
    std::uint32_t us = 0;
    if (r.count >= kMaxPwmChannels || !parse_u32(f, us) || us > 65535) return Status::kBadField;
    r.pulse_us[r.count++] = static_cast<std::uint16_t>(us);
  }
  if (r.count == 0) return Status::kBadField;
  out = r;
  return Status::kOk;
}

}  // namespace uuv::vehicle::proto
