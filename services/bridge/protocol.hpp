// The Foxglove WebSocket protocol as uuv_bridge speaks it (docs/bridge.md): the parser of
// everything a client sends (pure: no I/O, no DDS; a fuzz target) and the builders of what
// the server sends. Spec: github.com/foxglove/ws-protocol, docs/spec.md.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace uuv::bridge {

/// Server -> client binary opcodes.
inline constexpr std::uint8_t kOpMessageData = 0x01;
inline constexpr std::uint8_t kOpTime = 0x02;
/// Client -> server binary opcode of clientPublish data.
inline constexpr std::uint8_t kOpClientMessageData = 0x01;

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

struct SubscribeMsg {
  struct Item {
    std::uint32_t id = 0;
    std::uint32_t channel_id = 0;
  };
  std::vector<Item> subscriptions;
};
struct UnsubscribeMsg {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientAdvertiseMsg {
  struct Channel {
    std::uint32_t id = 0;
    std::string topic;
    std::string encoding;
    std::string schema_name;
  };
  std::vector<Channel> channels;
};
struct ClientUnadvertiseMsg {
  std::vector<std::uint32_t> channel_ids;
};
struct ClientDataMsg {
  std::uint32_t channel_id = 0;
  std::string_view payload;  ///< points into the frame given to parse_binary
};
/// A frame that is not a message of the protocol, or an op the bridge does not serve; the
/// text says why (it goes back to the client as a status).
struct ParseError {
  std::string message;
};

using ClientMessage = std::variant<ParseError, SubscribeMsg, UnsubscribeMsg, ClientAdvertiseMsg,
                                   ClientUnadvertiseMsg, ClientDataMsg>;

/// A text frame (JSON with "op").
ClientMessage parse_text(std::string_view frame);
/// A binary frame (opcode byte, then its fields, little endian).
ClientMessage parse_binary(std::string_view frame);

/// What a client publishes on uuv/depth_goal (encoding json). Every field but depth is
/// optional; unknown fields are an error (a misspelt "arrival_time" must not silently
/// become a time-optimal goal).
struct GoalJson {
  std::string vehicle_id;  ///< empty: the bridge's --vehicle-id
  std::string depth;       ///< a JSON number, or a string parsed like uuv_goal's --depth
  std::string mode = "time-optimal";
  double arrival_time_s = 0;
  std::uint32_t goal_id = 0;  ///< 0: time based
};
bool parse_goal_json(std::string_view payload, GoalJson& out, std::string& error);

/// What a client publishes on uuv/abort (encoding json): {} or {"vehicle_id": "..."}.
bool parse_abort_json(std::string_view payload, std::string& vehicle_id, std::string& error);

// ---- server -> client -----------------------------------------------------------------

struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;  ///< fully qualified IDL name, e.g. uuv::msg::VehicleState
  std::string schema;       ///< the self-contained IDL text (includes resolved)
};

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::string& session_id,
                             const std::vector<std::pair<std::string, std::string>>& metadata);
std::string advertise_json(const std::vector<ChannelInfo>& channels);
std::string status_json(StatusLevel level, const std::string& message, const std::string& id = {});

/// opcode 1, uint32 subscription id, uint64 timestamp [ns], the CDR bytes.
std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view cdr);
/// opcode 2, uint64 timestamp [ns].
std::string time_frame(std::uint64_t timestamp_ns);

}  // namespace uuv::bridge
