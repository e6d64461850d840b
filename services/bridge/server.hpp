// The WebSocket + HTTP side of uuv_bridge (Boost.Beast on one Asio thread): handshake checks
// (subprotocol, Origin, token, client limit), the Foxglove session state (subscriptions,
// client channels), per-client bounded queues, the static console files. DDS is not seen
// here: data comes in through publish_*() (any thread), goals go out through Callbacks.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "protocol.hpp"

namespace spdlog {
class logger;
}

namespace uuv::bridge {

enum class Role { kReadOnly, kControl };

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;
  std::string read_token;                    ///< empty: reading needs no token
  std::string control_token;                 ///< empty: nobody may publish
  std::vector<std::string> allowed_origins;  ///< a browser's Origin must be one of them
  std::size_t max_clients = 8;
  std::size_t max_message_bytes = 64 * 1024;  ///< incoming frames/messages (close 1009)
  std::size_t max_header_bytes = 8 * 1024;    ///< HTTP request head (431 beyond)
  std::size_t data_queue = 256;               ///< per client: oldest data dropped beyond
  std::size_t control_queue = 1024;           ///< per client: the client is disconnected beyond
  double goals_per_s = 5;                     ///< per client, abort exempt
  std::string www_dir;                        ///< console files ("" = none)
  std::string name = "uuv_bridge";
  std::vector<std::pair<std::string, std::string>> metadata;  ///< serverInfo metadata
  std::shared_ptr<spdlog::logger> log;                        ///< required
};

/// What a client's publication turns into. Each returns "" when it was sent to DDS, else
/// the reason it was not (sent back to that client as an error status).
struct Callbacks {
  /// A goal from clientPublish on uuv/depth_goal; `goal_id` is set to the id sent.
  std::function<std::string(const GoalJson&, std::uint32_t& goal_id, std::string& vehicle_id)> goal;
  /// An abort (hold at the current depth) from clientPublish on uuv/abort.
  std::function<std::string(const std::string& vehicle_id, std::uint32_t& goal_id,
                            std::string& used_vehicle_id)>
      abort;
  /// GET /api/<name>?<query> of the console (JSON answer), or nullptr.
  std::function<std::string(const std::string& name, const std::string& query, int& http_status)>
      api;
};

struct ServerCounters {
  std::uint64_t clients_accepted = 0;
  std::uint64_t handshakes_rejected = 0;
  std::uint64_t data_dropped = 0;        ///< oldest data dropped from a full client queue
  std::uint64_t clients_overflowed = 0;  ///< disconnected: control queue full
  std::uint64_t messages_sent = 0;
  std::uint64_t goals_sent = 0;
  std::uint64_t goals_refused = 0;  ///< validation, rate limit, permission
  std::uint64_t client_errors = 0;  ///< status errors sent for bad client frames
};

class Server {
 public:
  Server(ServerOptions options, std::vector<ChannelInfo> channels, Callbacks callbacks);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds and listens (throws std::runtime_error naming the address when it cannot), then
  /// serves on its own thread until stop().
  void start();
  void stop();

  /// Any thread, never blocks: a sample of `channel_id` to every subscribed client.
  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string cdr);
  /// Any thread: the stack clock to every client.
  void publish_time(std::uint64_t timestamp_ns);
  /// Any thread: a status about goal `goal_id` of `vehicle_id` to the client that sent it.
  void goal_status(const std::string& vehicle_id, std::uint32_t goal_id, StatusLevel level,
                   const std::string& message);

  /// A copy (taken on the server thread; blocks until it is).
  ServerCounters counters();
  std::uint16_t bound_port() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

/// Equal texts, in a time that depends only on `expected`'s length (token checks).
bool constant_time_equal(const std::string& given, const std::string& expected);

/// The value of `key` in a URL query ("a=1&token=x" -> "x" for "token"), percent-decoded.
std::string query_value(const std::string& query, const std::string& key);

}  // namespace uuv::bridge
