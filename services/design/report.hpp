// Ordered key/value output of uuv_design: aligned text or a flat JSON object.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace uuv::design {

class Report {
 public:
  void num(const std::string& key, double v) { items_.push_back({key, fmt(v), false}); }
  void str(const std::string& key, const std::string& v) { items_.push_back({key, v, true}); }
  void print(bool json, std::FILE* out = stdout) const {
    if (json) {
      std::fputs("{", out);
      for (std::size_t i = 0; i < items_.size(); ++i) {
        const auto& it = items_[i];
        std::fprintf(out, "%s\"%s\": ", i ? ", " : "", it.key.c_str());
        if (it.quoted)
          std::fprintf(out, "\"%s\"", escape(it.value).c_str());
        else
          std::fputs(it.value.c_str(), out);
      }
      std::fputs("}\n", out);
      return;
    }
    std::size_t w = 0;
    for (const auto& it : items_) w = std::max(w, it.key.size());
    for (const auto& it : items_)
      std::fprintf(out, "%-*s  %s\n", static_cast<int>(w), it.key.c_str(), it.value.c_str());
  }

 private:
  struct Item {
    std::string key, value;
    bool quoted;
  };
  static std::string fmt(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  }
  static std::string escape(const std::string& s) {
    std::string o;
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      if (c == '\n') {
        o += "\\n";
        continue;
      }
      o += c;
    }
    return o;
  }
  std::vector<Item> items_;
};

}  // namespace uuv::design
