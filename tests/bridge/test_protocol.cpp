// The client-frame parser and the server frames of uuv_bridge (services/bridge/protocol.hpp),
// and the token / query helpers of the server.
#include <gtest/gtest.h>

#include <string>

#include "protocol.hpp"
#include "server.hpp"

namespace uuv::bridge {
namespace {

template <class T>
const T* as(const ClientMessage& m) {
  return std::get_if<T>(&m);
}

std::string error_of(const ClientMessage& m) {
  const auto* e = as<ParseError>(m);
  return e ? e->message : std::string("(no error)");
}

TEST(BridgeProtocol, Subscribe) {
  const auto m = parse_text(
      R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":5},{"id":4,"channelId":1}]})");
  const auto* s = as<SubscribeMsg>(m);
  ASSERT_NE(s, nullptr) << error_of(m);
  ASSERT_EQ(s->subscriptions.size(), 2u);
  EXPECT_EQ(s->subscriptions[0].id, 3u);
  EXPECT_EQ(s->subscriptions[0].channel_id, 5u);
  EXPECT_EQ(s->subscriptions[1].channel_id, 1u);
}

TEST(BridgeProtocol, BadFramesAreErrorsNamingTheProblem) {
  EXPECT_EQ(error_of(parse_text("nope")), "not a JSON object");
  EXPECT_EQ(error_of(parse_text("[1]")), "not a JSON object");
  EXPECT_EQ(error_of(parse_text(R"({"op":1})")), "no 'op' string");
  EXPECT_EQ(error_of(parse_text(R"({"op":"getParameters"})")), "unsupported op 'getParameters'");
  EXPECT_EQ(error_of(parse_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})")),
            "subscribe: 'id' must be in 0..4294967295");
  EXPECT_EQ(error_of(parse_text(
                R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})")),
            "subscribe: 'id' must be in 0..4294967295");
  EXPECT_EQ(
      error_of(parse_text(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})")),
      "subscribe: 'id' must be an integer");
  EXPECT_EQ(error_of(parse_text(R"({"op":"unsubscribe","subscriptionIds":"1"})")),
            "unsubscribe: 'subscriptionIds' must be an array of at most 1024 integers");
  EXPECT_EQ(error_of(parse_binary("")), "empty binary frame");
  EXPECT_EQ(error_of(parse_binary(std::string("\x02", 1))), "unsupported binary opcode 2");
  EXPECT_EQ(error_of(parse_binary(std::string("\x01\x00\x00", 3))),
            "message data: shorter than its 5-byte header");
}

TEST(BridgeProtocol, ClientAdvertiseAndData) {
  const auto a = parse_text(
      R"({"op":"advertise","channels":[{"id":2,"topic":"uuv/depth_goal","encoding":"json","schemaName":"g"}]})");
  const auto* adv = as<ClientAdvertiseMsg>(a);
  ASSERT_NE(adv, nullptr) << error_of(a);
  ASSERT_EQ(adv->channels.size(), 1u);
  EXPECT_EQ(adv->channels[0].id, 2u);
  EXPECT_EQ(adv->channels[0].topic, "uuv/depth_goal");
  EXPECT_EQ(adv->channels[0].encoding, "json");
  const std::string frame = std::string("\x01\x02\x01\x00\x00", 5) + "{}";
  const auto d = parse_binary(frame);
  const auto* data = as<ClientDataMsg>(d);
  ASSERT_NE(data, nullptr) << error_of(d);
  EXPECT_EQ(data->channel_id, 0x102u);
  EXPECT_EQ(data->payload, "{}");
}

TEST(BridgeProtocol, GoalJson) {
  GoalJson g;
  std::string error;
  ASSERT_TRUE(parse_goal_json(
      R"({"depth_m":12.5,"mode":"timed","arrival_time_s":30,"goal_id":9,"vehicle_id":"v"})", g,
      error))
      << error;
  EXPECT_EQ(g.depth, "12.5");
  EXPECT_EQ(g.mode, "timed");
  EXPECT_EQ(g.arrival_time_s, 30);
  EXPECT_EQ(g.goal_id, 9u);
  EXPECT_EQ(g.vehicle_id, "v");
  ASSERT_TRUE(parse_goal_json(R"({"depth_m":"nan"})", g, error)) << error;
  EXPECT_EQ(g.depth, "nan");  // judged later, like uuv_goal's --depth
  EXPECT_FALSE(parse_goal_json(R"({"mode":"timed"})", g, error));
  EXPECT_EQ(error, "goal: 'depth_m' is required");
  EXPECT_FALSE(parse_goal_json(R"({"depth_m":1,"arrival":3})", g, error));
  EXPECT_NE(error.find("unknown field 'arrival'"), std::string::npos) << error;
  EXPECT_FALSE(parse_goal_json(R"({"depth_m":true})", g, error));
  EXPECT_FALSE(parse_goal_json(R"({"depth_m":1,"goal_id":-4})", g, error));
  EXPECT_FALSE(parse_goal_json(R"({"depth_m":1,"goal_id":0})", g, error));
  EXPECT_EQ(error, "'goal_id' must be in 1..4294967295 (leave it out for a time-based id)");
  std::string vehicle;
  EXPECT_TRUE(parse_abort_json("{}", vehicle, error));
  EXPECT_TRUE(parse_abort_json(R"({"vehicle_id":"a"})", vehicle, error));
  EXPECT_EQ(vehicle, "a");
  EXPECT_FALSE(parse_abort_json(R"({"depth_m":1})", vehicle, error));
}

TEST(BridgeProtocol, ServerFrames) {
  const std::string m =
      message_data_frame(0x01020304u, 0x1122334455667788ull, std::string("\x00\x01\x00\x00", 4));
  ASSERT_EQ(m.size(), 13u + 4u);
  EXPECT_EQ(static_cast<unsigned char>(m[0]), 1u);
  EXPECT_EQ(static_cast<unsigned char>(m[1]), 0x04u);  // little endian
  EXPECT_EQ(static_cast<unsigned char>(m[4]), 0x01u);
  EXPECT_EQ(static_cast<unsigned char>(m[5]), 0x88u);
  EXPECT_EQ(static_cast<unsigned char>(m[12]), 0x11u);
  const std::string t = time_frame(5);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(static_cast<unsigned char>(t[0]), 2u);
  EXPECT_EQ(static_cast<unsigned char>(t[1]), 5u);
  EXPECT_NE(status_json(StatusLevel::kError, "bad \xff byte").find("\"level\":2"),
            std::string::npos);
}

TEST(BridgeServer, TokensAndQuery) {
  EXPECT_TRUE(constant_time_equal("abcdef0123456789", "abcdef0123456789"));
  EXPECT_FALSE(constant_time_equal("abcdef0123456788", "abcdef0123456789"));
  EXPECT_FALSE(constant_time_equal("abcdef012345678", "abcdef0123456789"));
  EXPECT_FALSE(constant_time_equal("abcdef01234567890", "abcdef0123456789"));
  EXPECT_FALSE(constant_time_equal("", "abcdef0123456789"));
  EXPECT_EQ(query_value("a=1&token=x%2By&b", "token"), "x+y");
  EXPECT_EQ(query_value("token=", "token"), "");
  EXPECT_EQ(query_value("tok=1", "token"), "");
  EXPECT_EQ(query_value("a=%zz", "a"), "%zz");
}

}  // namespace
}  // namespace uuv::bridge
