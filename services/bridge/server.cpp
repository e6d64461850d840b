#include "server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace uuv::bridge {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using SteadyClock = std::chrono::steady_clock;

namespace {

constexpr std::string_view kSdkSubprotocol = "foxglove.sdk.v1";
constexpr std::string_view kLegacySubprotocol = "foxglove.websocket.v1";
/// The only topics a client may publish on (clientPublish, encoding json).
constexpr std::string_view kGoalTopic = "uuv/depth_goal";
constexpr std::string_view kAbortTopic = "uuv/abort";
/// A client has this long to send its HTTP request head.
constexpr auto kHandshakeTimeout = std::chrono::seconds(10);
constexpr int kSendBuffer = 64 * 1024;
constexpr std::size_t kMaxGoalOwners = 4096;

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

/// The subprotocol to answer: foxglove.sdk.v1 when offered, else foxglove.websocket.v1,
/// else "" (the handshake is refused).
std::string choose_subprotocol(std::string_view offered) {
  bool sdk = false;
  bool legacy = false;
  std::size_t start = 0;
  while (start <= offered.size()) {
    const auto comma = offered.find(',', start);
    const auto end = comma == std::string_view::npos ? offered.size() : comma;
    const std::string item = trim(offered.substr(start, end - start));
    if (item == kSdkSubprotocol) sdk = true;
    if (item == kLegacySubprotocol) legacy = true;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (sdk) return std::string(kSdkSubprotocol);
  if (legacy) return std::string(kLegacySubprotocol);
  return {};
}

std::string random_session_id() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex;
  for (int i = 0; i < 4; ++i) s << rd();
  return s.str();
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percent_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const int hi = hex_value(s[i + 1]);
      const int lo = hex_value(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
        continue;
      }
    }
    out.push_back(s[i] == '+' ? ' ' : s[i]);
  }
  return out;
}

std::string content_type(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace

bool constant_time_equal(const std::string& given, const std::string& expected) {
  // Every byte of `expected` is looked at whatever `given` holds: the time says nothing
  // about where the first difference is.
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    diff |= static_cast<unsigned char>(g ^ static_cast<unsigned char>(expected[i]));
  }
  return diff == 0;
}

std::string query_value(const std::string& query, const std::string& key) {
  std::size_t start = 0;
  while (start <= query.size()) {
    const auto amp = query.find('&', start);
    const auto end = amp == std::string::npos ? query.size() : amp;
    const std::string_view item(query.data() + start, end - start);
    const auto eq = item.find('=');
    if (eq != std::string_view::npos && percent_decode(item.substr(0, eq)) == key)
      return percent_decode(item.substr(eq + 1));
    if (amp == std::string::npos) break;
    start = amp + 1;
  }
  return {};
}

class WsSession;

struct Server::Impl : std::enable_shared_from_this<Server::Impl> {
  ServerOptions opt;
  std::vector<ChannelInfo> channels;
  std::set<std::uint32_t> channel_ids;
  Callbacks cb;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::uint16_t port = 0;
  // Server thread only:
  ServerCounters counters;
  std::set<std::shared_ptr<WsSession>> sessions;
  std::map<std::pair<std::string, std::uint32_t>, std::weak_ptr<WsSession>> goal_owner;

  /// Who sent goal `goal_id` of `vehicle` (its statuses go back to that client). Entries of
  /// clients that are gone are dropped when the map grows (it holds at most a few thousand).
  void remember_goal(const std::string& vehicle, std::uint32_t goal_id,
                     std::weak_ptr<WsSession> session) {
    if (goal_owner.size() >= kMaxGoalOwners) {
      for (auto it = goal_owner.begin(); it != goal_owner.end();)
        it = it->second.expired() ? goal_owner.erase(it) : std::next(it);
      if (goal_owner.size() >= kMaxGoalOwners) goal_owner.erase(goal_owner.begin());
    }
    goal_owner[{vehicle, goal_id}] = std::move(session);
  }

  void do_accept();
  void broadcast(std::uint32_t channel_id, std::uint64_t ts,
                 const std::shared_ptr<std::string>& cdr);
  void broadcast_time(std::uint64_t ts);
};

// ---- one WebSocket client ------------------------------------------------------------

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, std::shared_ptr<Server::Impl> server, Role role, std::string peer)
      : ws_(std::move(socket)), server_(std::move(server)), role_(role), peer_(std::move(peer)) {}

  void accept(http::request<http::string_body> req, std::string subprotocol) {
    subprotocol_ = subprotocol;
    // A small kernel send buffer: what a slow client cannot take piles up in this session's
    // bounded queues (oldest data dropped, counted) instead of megabytes of socket buffer.
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(
        net::socket_base::send_buffer_size(kSendBuffer), ignored);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([subprotocol](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, subprotocol);
      res.set(http::field::server, "uuv_bridge");
    }));
    ws_.read_message_max(server_->opt.max_message_bytes);
    req_ = std::move(req);
    ws_.async_accept(req_, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  /// Data (message data, time): the oldest is dropped when the queue is full.
  void send_data(std::shared_ptr<const std::string> frame) {
    if (closed_) return;
    if (data_.size() >= server_->opt.data_queue) {
      data_.pop_front();
      ++server_->counters.data_dropped;
      ++dropped_;
    }
    data_.push_back(std::move(frame));
    write_next();
  }

  /// Control (serverInfo, advertise, status): never dropped; a client that lets them pile
  /// up beyond the control queue is disconnected.
  void send_control(std::string text) {
    if (closed_) return;
    if (control_.size() >= server_->opt.control_queue) {
      ++server_->counters.clients_overflowed;
      server_->opt.log->warn("client {}: control queue full ({} messages): disconnected", peer_,
                             control_.size());
      hard_close();
      return;
    }
    control_.push_back(std::make_shared<const std::string>(std::move(text)));
    write_next();
  }

  void status(StatusLevel level, const std::string& message) {
    send_control(status_json(level, message));
  }

  /// Subscription ids of this client on `channel_id`.
  const std::vector<std::uint32_t>* subscriptions_of(std::uint32_t channel_id) const {
    const auto it = by_channel_.find(channel_id);
    return it == by_channel_.end() ? nullptr : &it->second;
  }

  bool closed() const { return closed_; }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) {
      server_->opt.log->info("client {}: WebSocket handshake failed: {}", peer_, ec.message());
      return;
    }
    server_->sessions.insert(shared_from_this());
    ++server_->counters.clients_accepted;
    server_->opt.log->info("client {} connected ({}, {}), {} client(s)", peer_, subprotocol_,
                           role_ == Role::kControl ? "control" : "read-only",
                           server_->sessions.size());
    std::vector<std::string> caps = {"time"};
    if (role_ == Role::kControl) caps.emplace_back("clientPublish");
    send_control(
        server_info_json(server_->opt.name, caps, random_session_id(), server_->opt.metadata));
    send_control(advertise_json(server_->channels));
    do_read();
  }

  void do_read() {
    ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      if (ec == websocket::error::message_too_big)
        server_->opt.log->warn("client {}: message beyond {} bytes: closed (1009)", peer_,
                               server_->opt.max_message_bytes);
      finish(ec == websocket::error::closed ? "closed by the client" : ec.message());
      return;
    }
    const std::string frame = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    const ClientMessage m = ws_.got_text() ? parse_text(frame) : parse_binary(frame);
    std::visit([this](const auto& msg) { handle(msg); }, m);
    if (!closed_) do_read();
  }

  void error(const std::string& message) {
    ++server_->counters.client_errors;
    status(StatusLevel::kError, message);
  }

  void handle(const ParseError& e) { error(e.message); }

  void handle(const SubscribeMsg& m) {
    for (const auto& s : m.subscriptions) {
      if (server_->channel_ids.count(s.channel_id) == 0) {
        error("subscribe: unknown channel id " + std::to_string(s.channel_id));
        continue;
      }
      if (subs_.count(s.id) != 0) {
        error("subscribe: subscription id " + std::to_string(s.id) + " is already in use");
        continue;
      }
      subs_[s.id] = s.channel_id;
      by_channel_[s.channel_id].push_back(s.id);
    }
  }

  void handle(const UnsubscribeMsg& m) {
    for (const auto id : m.subscription_ids) {
      const auto it = subs_.find(id);
      if (it == subs_.end()) {
        error("unsubscribe: unknown subscription id " + std::to_string(id));
        continue;
      }
      auto& list = by_channel_[it->second];
      list.erase(std::remove(list.begin(), list.end(), id), list.end());
      if (list.empty()) by_channel_.erase(it->second);
      subs_.erase(it);
    }
  }

  void handle(const ClientAdvertiseMsg& m) {
    if (role_ != Role::kControl) {
      ++server_->counters.goals_refused;
      error("advertise: publishing needs the control token");
      return;
    }
    for (const auto& c : m.channels) {
      if (c.topic != kGoalTopic && c.topic != kAbortTopic) {
        error("advertise: topic '" + c.topic + "' is not publishable (only " +
              std::string(kGoalTopic) + " and " + std::string(kAbortTopic) + ")");
        continue;
      }
      if (c.encoding != "json") {
        error("advertise: " + c.topic + ": encoding '" + c.encoding + "' (only json)");
        continue;
      }
      if (client_channels_.count(c.id) != 0) {
        error("advertise: client channel id " + std::to_string(c.id) + " is already in use");
        continue;
      }
      client_channels_[c.id] = c.topic;
    }
  }

  void handle(const ClientUnadvertiseMsg& m) {
    for (const auto id : m.channel_ids) {
      if (client_channels_.erase(id) == 0)
        error("unadvertise: unknown client channel id " + std::to_string(id));
    }
  }

  void handle(const ClientDataMsg& m) {
    const auto it = client_channels_.find(m.channel_id);
    if (it == client_channels_.end()) {
      ++server_->counters.goals_refused;
      error("message data: client channel " + std::to_string(m.channel_id) + " is not advertised");
      return;
    }
    std::string why;
    std::uint32_t goal_id = 0;
    std::string vehicle;
    if (it->second == kAbortTopic) {
      std::string requested;
      if (!parse_abort_json(m.payload, requested, why)) {
        ++server_->counters.goals_refused;
        error(why);
        return;
      }
      why =
          server_->cb.abort ? server_->cb.abort(requested, goal_id, vehicle) : "abort: not served";
      if (!why.empty()) {
        ++server_->counters.goals_refused;
        error(why);
        return;
      }
      server_->remember_goal(vehicle, goal_id, weak_from_this());
      ++server_->counters.goals_sent;
      status(StatusLevel::kInfo,
             "abort: hold goal " + std::to_string(goal_id) + " sent (vehicle " + vehicle + ")");
      return;
    }
    // A goal: at most goals_per_s within any second (the refused ones count too: a client
    // that floods gets nothing through until it slows down).
    const auto now = SteadyClock::now();
    while (!goal_times_.empty() && now - goal_times_.front() >= std::chrono::seconds(1))
      goal_times_.pop_front();
    if (static_cast<double>(goal_times_.size()) >= server_->opt.goals_per_s) {
      ++server_->counters.goals_refused;
      error("goal: rate limit (" + std::to_string(static_cast<int>(server_->opt.goals_per_s)) +
            " goals/s per client): refused");
      return;
    }
    goal_times_.push_back(now);
    GoalJson g;
    if (!parse_goal_json(m.payload, g, why)) {
      ++server_->counters.goals_refused;
      error(why);
      return;
    }
    why = server_->cb.goal ? server_->cb.goal(g, goal_id, vehicle) : "goal: not served";
    if (!why.empty()) {
      ++server_->counters.goals_refused;
      error(why);
      return;
    }
    server_->remember_goal(vehicle, goal_id, weak_from_this());
    ++server_->counters.goals_sent;
    status(StatusLevel::kInfo,
           "goal " + std::to_string(goal_id) + ": sent (vehicle " + vehicle + ")");
  }

  void write_next() {
    if (writing_ || closed_) return;
    std::shared_ptr<const std::string> next;
    bool text = false;
    if (!control_.empty()) {
      next = std::move(control_.front());
      control_.pop_front();
      text = true;
    } else if (!data_.empty()) {
      next = std::move(data_.front());
      data_.pop_front();
    } else {
      return;
    }
    writing_ = true;
    ws_.text(text);
    ws_.async_write(net::buffer(*next),
                    [self = shared_from_this(), next](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      if (ec) {
                        self->finish(ec.message());
                        return;
                      }
                      ++self->server_->counters.messages_sent;
                      self->write_next();
                    });
  }

  void hard_close() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
    finish("disconnected by the bridge");
  }

  void finish(const std::string& why) {
    if (closed_) return;
    closed_ = true;
    data_.clear();
    control_.clear();
    if (server_->sessions.erase(shared_from_this()) != 0)
      server_->opt.log->info("client {} gone ({}; {} data message(s) dropped), {} client(s)", peer_,
                             why, dropped_, server_->sessions.size());
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Server::Impl> server_;
  http::request<http::string_body> req_;  ///< the upgrade request, until accepted
  Role role_;
  std::string peer_;
  std::string subprotocol_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> control_;
  std::deque<std::shared_ptr<const std::string>> data_;
  bool writing_ = false;
  bool closed_ = false;
  std::uint64_t dropped_ = 0;
  std::map<std::uint32_t, std::uint32_t> subs_;  ///< subscription id -> channel id
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_channel_;
  std::map<std::uint32_t, std::string> client_channels_;  ///< client channel id -> topic
  std::deque<SteadyClock::time_point> goal_times_;
};

// ---- the HTTP request before the upgrade (or a plain GET) ------------------------------

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, std::shared_ptr<Server::Impl> server)
      : stream_(std::move(socket)), server_(std::move(server)) {
    beast::error_code ec;
    const auto ep = stream_.socket().remote_endpoint(ec);
    peer_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  void run() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(server_->opt.max_header_bytes));
    parser_->body_limit(server_->opt.max_message_bytes);
    stream_.expires_after(kHandshakeTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

 private:
  void on_read(beast::error_code ec, std::size_t) {
    if (ec == http::error::header_limit) {
      reject(http::status::request_header_fields_too_large, "request head beyond 8 KiB");
      return;
    }
    if (ec == http::error::body_limit) {
      reject(http::status::payload_too_large, "request body too large");
      return;
    }
    if (ec) return;
    http::request<http::string_body> req = parser_->release();
    const std::string target(req.target());
    const auto q = target.find('?');
    path_ = target.substr(0, q);
    const std::string query = q == std::string::npos ? std::string() : target.substr(q + 1);
    if (websocket::is_upgrade(req)) {
      upgrade(std::move(req), query);
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      reject(http::status::method_not_allowed, "only GET");
      return;
    }
    if (path_.rfind("/api/", 0) == 0) {
      Role role = Role::kReadOnly;
      if (!authorize(query, role)) return;
      int status = 404;
      std::string body = server_->cb.api ? server_->cb.api(path_.substr(5), query, status)
                                         : std::string("{\"error\":\"no api\"}");
      respond(static_cast<http::status>(status), std::move(body), "application/json");
      return;
    }
    serve_file();
  }

  /// The token check of a WebSocket or API request; false when it already answered 401.
  bool authorize(const std::string& query, Role& role) {
    const std::string token = query_value(query, "token");
    const auto& o = server_->opt;
    const bool control = !o.control_token.empty() && constant_time_equal(token, o.control_token);
    const bool read = !o.read_token.empty() && constant_time_equal(token, o.read_token);
    if (control) {
      role = Role::kControl;
      return true;
    }
    if (read || (o.read_token.empty() && token.empty())) {
      role = Role::kReadOnly;
      return true;
    }
    reject(http::status::unauthorized,
           token.empty() ? "a token is required (?token=)" : "the token is not valid");
    return false;
  }

  void upgrade(http::request<http::string_body> req, const std::string& query) {
    const std::string subprotocol =
        choose_subprotocol(std::string(req[http::field::sec_websocket_protocol]));
    if (subprotocol.empty()) {
      reject(http::status::bad_request,
             "no supported subprotocol: offer foxglove.sdk.v1 or foxglove.websocket.v1");
      return;
    }
    const auto origin = req.find(http::field::origin);
    if (origin != req.end()) {
      const std::string o(origin->value());
      const auto& allowed = server_->opt.allowed_origins;
      if (std::find(allowed.begin(), allowed.end(), o) == allowed.end()) {
        reject(http::status::forbidden, "Origin '" + o + "' is not allowed (--allow-origin)");
        return;
      }
    }
    Role role = Role::kReadOnly;
    if (!authorize(query, role)) return;
    if (server_->sessions.size() >= server_->opt.max_clients) {
      reject(http::status::service_unavailable,
             "already " + std::to_string(server_->opt.max_clients) + " clients");
      return;
    }
    stream_.expires_never();
    auto session =
        std::make_shared<WsSession>(stream_.release_socket(), server_, role, std::move(peer_));
    session->accept(std::move(req), subprotocol);
  }

  void serve_file() {
    namespace fs = std::filesystem;
    const auto& root = server_->opt.www_dir;
    std::string rel = path_ == "/" ? std::string("/index.html") : path_;
    if (root.empty() || rel.find("..") != std::string::npos ||
        rel.find('\\') != std::string::npos) {
      reject(http::status::not_found, "not found");
      return;
    }
    const fs::path file = fs::path(root) / rel.substr(1);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      reject(http::status::not_found, "not found");
      return;
    }
    std::ifstream in(file, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    respond(http::status::ok, body.str(), content_type(file));
  }

  void reject(http::status status, const std::string& why) {
    ++server_->counters.handshakes_rejected;
    // The path only: the query may hold a token, which is never logged.
    server_->opt.log->info("HTTP {} {} from {}: {}", static_cast<int>(status), path_, peer_, why);
    respond(status, why + "\n", "text/plain; charset=utf-8");
  }

  void respond(http::status status, std::string body, const std::string& type) {
    auto res = std::make_shared<http::response<http::string_body>>(status, 11);
    res->set(http::field::server, "uuv_bridge");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res](beast::error_code, std::size_t) {
                        beast::error_code ignored;
                        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                      });
  }

  beast::tcp_stream stream_;
  std::shared_ptr<Server::Impl> server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::string peer_;
  std::string path_;
};

// ---- server --------------------------------------------------------------------------

void Server::Impl::do_accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(std::move(socket), self)->run();
    self->do_accept();
  });
}

void Server::Impl::broadcast(std::uint32_t channel_id, std::uint64_t ts,
                             const std::shared_ptr<std::string>& cdr) {
  for (const auto& s : sessions) {
    const auto* subs = s->subscriptions_of(channel_id);
    if (subs == nullptr) continue;
    for (const auto id : *subs)
      s->send_data(std::make_shared<const std::string>(message_data_frame(id, ts, *cdr)));
  }
}

void Server::Impl::broadcast_time(std::uint64_t ts) {
  const auto frame = std::make_shared<const std::string>(time_frame(ts));
  for (const auto& s : sessions) s->send_data(frame);
}

Server::Server(ServerOptions options, std::vector<ChannelInfo> channels, Callbacks callbacks)
    : impl_(std::make_shared<Impl>()) {
  impl_->opt = std::move(options);
  impl_->channels = std::move(channels);
  for (const auto& c : impl_->channels) impl_->channel_ids.insert(c.id);
  impl_->cb = std::move(callbacks);
}

Server::~Server() { stop(); }

void Server::start() {
  beast::error_code ec;
  const auto address = net::ip::make_address(impl_->opt.address, ec);
  if (ec) throw std::runtime_error("--address '" + impl_->opt.address + "' is not an IP address");
  const tcp::endpoint ep(address, impl_->opt.port);
  auto& a = impl_->acceptor;
  a.open(ep.protocol(), ec);
  if (!ec) a.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(ep, ec);
  if (!ec) a.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + impl_->opt.address + ":" +
                             std::to_string(impl_->opt.port) + ": " + ec.message());
  impl_->port = a.local_endpoint().port();
  impl_->do_accept();
  impl_->thread = std::thread([impl = impl_] { impl->ioc.run(); });
}

void Server::stop() {
  if (!impl_->thread.joinable()) return;
  net::post(impl_->ioc, [impl = impl_] {
    beast::error_code ignored;
    impl->acceptor.close(ignored);
    impl->sessions.clear();
  });
  impl_->ioc.stop();
  impl_->thread.join();
}

void Server::publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string cdr) {
  auto data = std::make_shared<std::string>(std::move(cdr));
  net::post(impl_->ioc, [impl = impl_, channel_id, timestamp_ns, data] {
    impl->broadcast(channel_id, timestamp_ns, data);
  });
}

void Server::publish_time(std::uint64_t timestamp_ns) {
  net::post(impl_->ioc, [impl = impl_, timestamp_ns] { impl->broadcast_time(timestamp_ns); });
}

void Server::goal_status(const std::string& vehicle_id, std::uint32_t goal_id, StatusLevel level,
                         const std::string& message) {
  net::post(impl_->ioc, [impl = impl_, vehicle_id, goal_id, level, message] {
    const auto it = impl->goal_owner.find({vehicle_id, goal_id});
    if (it == impl->goal_owner.end()) return;
    if (auto s = it->second.lock()) {
      if (!s->closed()) s->status(level, message);
    } else {
      impl->goal_owner.erase(it);
    }
  });
}

ServerCounters Server::counters() {
  if (!impl_->thread.joinable()) return impl_->counters;
  auto done = std::make_shared<std::promise<ServerCounters>>();
  auto result = done->get_future();
  net::post(impl_->ioc, [impl = impl_, done] { done->set_value(impl->counters); });
  if (result.wait_for(std::chrono::seconds(2)) != std::future_status::ready) return {};
  return result.get();
}

std::uint16_t Server::bound_port() const { return impl_->port; }

}  // namespace uuv::bridge
