// Fuzz target: everything a WebSocket client of uuv_bridge sends (services/bridge/protocol.hpp).
// The first input byte picks the frame type (even: text, odd: binary), the rest is the frame.
// Besides "never crash": a parsed message holds no more items than the frame could describe,
// and a client-data payload lies inside the frame; a goal or abort payload parses or names
// its error.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.hpp"
#include "protocol.hpp"

namespace bridge = uuv::bridge;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool text = (data[0] & 1u) == 0;
  const std::string_view frame(reinterpret_cast<const char*>(data) + 1, size - 1);
  const bridge::ClientMessage m = text ? bridge::parse_text(frame) : bridge::parse_binary(frame);
  if (const auto* s = std::get_if<bridge::SubscribeMsg>(&m)) {
    if (s->subscriptions.size() > frame.size())
      uuv::fuzz::finding("subscribe", "more items than bytes");
  }
  if (const auto* d = std::get_if<bridge::ClientDataMsg>(&m)) {
    if (d->payload.data() < frame.data() ||
        d->payload.data() + d->payload.size() > frame.data() + frame.size())
      uuv::fuzz::finding("message data", "payload outside the frame");
  }
  if (const auto* e = std::get_if<bridge::ParseError>(&m)) {
    if (e->message.empty()) uuv::fuzz::finding("parse error", "no message");
  }
  bridge::GoalJson goal;
  std::string error;
  if (!bridge::parse_goal_json(frame, goal, error) && error.empty())
    uuv::fuzz::finding("goal json", "refused without a reason");
  std::string vehicle;
  error.clear();
  if (!bridge::parse_abort_json(frame, vehicle, error) && error.empty())
    uuv::fuzz::finding("abort json", "refused without a reason");
  (void)bridge::status_json(bridge::StatusLevel::kError, std::string(frame));
  return 0;
}
