#include "protocol.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

namespace uuv::bridge {
namespace {

using Json = nlohmann::json;

/// Ids, counts and lists a client may send: bounded so that one frame never makes the
/// bridge allocate much more than the frame itself.
constexpr std::size_t kMaxListItems = 1024;
constexpr std::size_t kMaxNameLength = 256;

bool get_u32(const Json& object, const char* key, std::uint32_t& out, std::string& error) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) {
    error = std::string("'") + key + "' must be an integer";
    return false;
  }
  if (it->is_number_unsigned()) {
    const auto v = it->get<std::uint64_t>();
    if (v <= std::numeric_limits<std::uint32_t>::max()) {
      out = static_cast<std::uint32_t>(v);
      return true;
    }
  }
  error = std::string("'") + key + "' must be in 0..4294967295";
  return false;
}

bool get_string(const Json& object, const char* key, std::string& out, std::string& error) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string()) {
    error = std::string("'") + key + "' must be a string";
    return false;
  }
  out = it->get<std::string>();
  if (out.size() > kMaxNameLength) {
    error = std::string("'") + key + "' is longer than 256 characters";
    return false;
  }
  return true;
}

bool get_u32_list(const Json& object, const char* key, std::vector<std::uint32_t>& out,
                  std::string& error) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_array() || it->size() > kMaxListItems) {
    error = std::string("'") + key + "' must be an array of at most 1024 integers";
    return false;
  }
  for (const auto& v : *it) {
    if (!v.is_number_unsigned() ||
        v.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
      error = std::string("'") + key + "' must hold integers in 0..4294967295";
      return false;
    }
    out.push_back(static_cast<std::uint32_t>(v.get<std::uint64_t>()));
  }
  return true;
}

std::uint32_t read_u32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

ClientMessage error(std::string message) { return ParseError{std::move(message)}; }

/// Parses a JSON object (nullopt-like: discarded on a syntax error, never an exception).
Json parse_object(std::string_view text) {
  Json j = Json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Json();
  return j;
}

}  // namespace

ClientMessage parse_text(std::string_view frame) {
  const Json j = parse_object(frame);
  if (j.is_null()) return error("not a JSON object");
  const auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) return error("no 'op' string");
  const std::string op = op_it->get<std::string>();
  std::string why;
  if (op == "subscribe") {
    const auto it = j.find("subscriptions");
    if (it == j.end() || !it->is_array() || it->size() > kMaxListItems)
      return error("subscribe: 'subscriptions' must be an array of at most 1024 items");
    SubscribeMsg m;
    for (const auto& s : *it) {
      if (!s.is_object()) return error("subscribe: every subscription must be an object");
      SubscribeMsg::Item item;
      if (!get_u32(s, "id", item.id, why) || !get_u32(s, "channelId", item.channel_id, why))
        return error("subscribe: " + why);
      m.subscriptions.push_back(item);
    }
    return m;
  }
  if (op == "unsubscribe") {
    UnsubscribeMsg m;
    if (!get_u32_list(j, "subscriptionIds", m.subscription_ids, why))
      return error("unsubscribe: " + why);
    return m;
  }
  if (op == "advertise") {
    const auto it = j.find("channels");
    if (it == j.end() || !it->is_array() || it->size() > kMaxListItems)
      return error("advertise: 'channels' must be an array of at most 1024 items");
    ClientAdvertiseMsg m;
    for (const auto& c : *it) {
      if (!c.is_object()) return error("advertise: every channel must be an object");
      ClientAdvertiseMsg::Channel ch;
      if (!get_u32(c, "id", ch.id, why) || !get_string(c, "topic", ch.topic, why) ||
          !get_string(c, "encoding", ch.encoding, why))
        return error("advertise: " + why);
      if (c.contains("schemaName") && !get_string(c, "schemaName", ch.schema_name, why))
        return error("advertise: " + why);
      m.channels.push_back(std::move(ch));
    }
    return m;
  }
  if (op == "unadvertise") {
    ClientUnadvertiseMsg m;
    if (!get_u32_list(j, "channelIds", m.channel_ids, why)) return error("unadvertise: " + why);
    return m;
  }
  std::string shown = op.substr(0, 64);
  return error("unsupported op '" + shown + "'");
}

ClientMessage parse_binary(std::string_view frame) {
  if (frame.empty()) return error("empty binary frame");
  const auto opcode = static_cast<std::uint8_t>(frame[0]);
  if (opcode != kOpClientMessageData)
    return error("unsupported binary opcode " + std::to_string(opcode));
  if (frame.size() < 5) return error("message data: shorter than its 5-byte header");
  ClientDataMsg m;
  m.channel_id = read_u32(frame.data() + 1);
  m.payload = frame.substr(5);
  return m;
}

bool parse_goal_json(std::string_view payload, GoalJson& out, std::string& error) {
  const Json j = parse_object(payload);
  if (j.is_null()) {
    error = "goal: not a JSON object";
    return false;
  }
  GoalJson g;
  bool has_depth = false;
  for (const auto& [key, value] : j.items()) {
    if (key == "vehicle_id") {
      if (!get_string(j, "vehicle_id", g.vehicle_id, error)) return false;
    } else if (key == "depth_m") {
      has_depth = true;
      if (value.is_number()) {
        g.depth = value.dump();
      } else if (value.is_string() && value.get<std::string>().size() <= 64) {
        g.depth = value.get<std::string>();
      } else {
        error = "'depth_m' must be a number (or a number as text, e.g. \"nan\")";
        return false;
      }
    } else if (key == "mode") {
      if (!get_string(j, "mode", g.mode, error)) return false;
    } else if (key == "arrival_time_s") {
      if (!value.is_number()) {
        error = "'arrival_time_s' must be a number";
        return false;
      }
      g.arrival_time_s = value.get<double>();
    } else if (key == "goal_id") {
      // 0 would mean "time based" inside; a client that names an id names a real one.
      if (!get_u32(j, "goal_id", g.goal_id, error) || g.goal_id == 0) {
        error = "'goal_id' must be in 1..4294967295 (leave it out for a time-based id)";
        return false;
      }
    } else {
      error = "goal: unknown field '" + key.substr(0, 64) +
              "' (known: vehicle_id, depth_m, mode, arrival_time_s, goal_id)";
      return false;
    }
  }
  if (!has_depth) {
    error = "goal: 'depth_m' is required";
    return false;
  }
  out = std::move(g);
  return true;
}

bool parse_abort_json(std::string_view payload, std::string& vehicle_id, std::string& error) {
  const Json j = parse_object(payload);
  if (j.is_null()) {
    error = "abort: not a JSON object";
    return false;
  }
  std::string id;
  for (const auto& item : j.items()) {
    if (item.key() != "vehicle_id") {
      error = "abort: unknown field '" + item.key().substr(0, 64) + "' (known: vehicle_id)";
      return false;
    }
    if (!get_string(j, "vehicle_id", id, error)) return false;
  }
  vehicle_id = id;
  return true;
}

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::string& session_id,
                             const std::vector<std::pair<std::string, std::string>>& metadata) {
  Json meta = Json::object();
  for (const auto& [k, v] : metadata) meta[k] = v;
  Json j = {{"op", "serverInfo"},
            {"name", name},
            {"capabilities", capabilities},
            {"supportedEncodings", {"json"}},
            {"metadata", meta},
            {"sessionId", session_id}};
  return j.dump();
}

std::string advertise_json(const std::vector<ChannelInfo>& channels) {
  Json list = Json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "cdr"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "omgidl"}});
  return Json({{"op", "advertise"}, {"channels", list}}).dump();
}

std::string status_json(StatusLevel level, const std::string& message, const std::string& id) {
  Json j = {{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  // A client's text may be quoted back: replace invalid UTF-8 instead of throwing.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view cdr) {
  std::string out;
  out.reserve(13 + cdr.size());
  out.push_back(static_cast<char>(kOpMessageData));
  put_u32(out, subscription_id);
  put_u64(out, timestamp_ns);
  out.append(cdr.data(), cdr.size());
  return out;
}

std::string time_frame(std::uint64_t timestamp_ns) {
  std::string out;
  out.push_back(static_cast<char>(kOpTime));
  put_u64(out, timestamp_ns);
  return out;
}

}  // namespace uuv::bridge
