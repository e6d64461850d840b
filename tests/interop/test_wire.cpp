// The stack's endpoints announce no Fast DDS TypeObject / TypeIdentifier / TypeInformation
// (idl/Common.idl: vendor-neutral wire), seen from a second participant's discovery callbacks.
// Needs no Cyclone: the Fast DDS side of tests/interop. Domain 166.
// Positive control: a dynamic-type writer in the same run DOES announce type information, so
// the check can fail.
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypeBuilder.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using namespace std::chrono_literals;

constexpr uint32_t kDomain = 166;

struct Announced {
  std::string type_name;
  bool type_information = false;                             ///< PID_TYPE_INFORMATION
  bool type_identifier = false;                              ///< PID_TYPE_IDV1
  bool type_object = false;                                  ///< PID_TYPE_OBJECTV1
  std::vector<fdds::DataRepresentationId_t> representation;  ///< PID_DATA_REPRESENTATION
};

/// Records what remote endpoints announce, per "w:topic" / "r:topic".
class Observer : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*,
                              frtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status == frtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER)
      record("w:" + info.info.topicName().to_string(), info.info);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               frtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status == frtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER)
      record("r:" + info.info.topicName().to_string(), info.info);
  }
  bool has(const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    return seen_.count(key) != 0;
  }
  Announced get(const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    return seen_.at(key);
  }

 private:
  template <class ProxyData>
  void record(const std::string& key, const ProxyData& d) {
    Announced a;
    a.type_name = d.typeName().to_string();
    a.type_information = d.has_type_information() && d.type_information().assigned();
    a.type_identifier = d.has_type_id() && d.type_id().m_type_identifier._d() != 0;
    a.type_object = d.has_type() && d.type().m_type_object._d() != 0;
    a.representation = d.m_qos.representation.m_value;
    std::lock_guard<std::mutex> l(m_);
    seen_[key] = a;
  }
  std::mutex m_;
  std::map<std::string, Announced> seen_;
};

bool eventually(const std::function<bool()>& pred) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(Wire, StackEndpointsAnnounceNoTypeInformationButAFastDdsDynamicTypeDoes) {
  // GIVEN an observer participant on the test's domain
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(UUV_DDS_PROFILES_FILE),
            frtps::types::ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos oq;
  ASSERT_EQ(
      factory->get_participant_qos_from_profile(std::string(uuv::dds::kParticipantProfile), oq),
      frtps::types::ReturnCode_t::RETCODE_OK);
  Observer observer;
  fdds::DomainParticipant* obs =
      factory->create_participant(kDomain, oq, &observer, fdds::StatusMask::none());
  ASSERT_NE(obs, nullptr);

  {
    // WHEN the stack's participant creates a writer and a reader
    uuv::dds::ParticipantOptions o;
    o.domain_id = kDomain;
    o.profiles_file = UUV_DDS_PROFILES_FILE;
    o.name = "uuv_wire_test";
    uuv::dds::Participant stack(o);
    uuv::dds::Publisher<uuv::msg::DepthGoal> goal_out(stack);
    uuv::dds::Subscriber<uuv::msg::VehicleState> state_in(stack);

    // ... and, as a control, a writer of a Fast DDS dynamic type (registered with its
    // TypeObject, as fastddsgen -typeobject types were)
    using namespace frtps::types;
    DynamicTypeBuilderFactory* dyn = DynamicTypeBuilderFactory::get_instance();
    DynamicTypeBuilder_ptr b = dyn->create_struct_builder();
    b->add_member(0, "x", dyn->create_int32_type());
    b->set_name("uuv_test::Control");
    fdds::TypeSupport control_type(new DynamicPubSubType(b->build()));
    fdds::DomainParticipant* sp = stack.native();
    ASSERT_EQ(control_type.register_type(sp), ReturnCode_t::RETCODE_OK);
    fdds::Topic* control_topic =
        sp->create_topic("uuv_test/control", "uuv_test::Control", fdds::TOPIC_QOS_DEFAULT);
    ASSERT_NE(control_topic, nullptr);
    fdds::DataWriter* control =
        stack.core()->publisher()->create_datawriter(control_topic, fdds::DATAWRITER_QOS_DEFAULT);
    ASSERT_NE(control, nullptr);

    // THEN the observer discovers all three, and only the control carries type information
    ASSERT_TRUE(eventually([&] {
      return observer.has("w:uuv/depth_goal") && observer.has("r:uuv/vehicle_state") &&
             observer.has("w:uuv_test/control");
    })) << "discovery within 10 s";
    for (const char* key : {"w:uuv/depth_goal", "r:uuv/vehicle_state"}) {
      const Announced a = observer.get(key);
      EXPECT_FALSE(a.type_information) << key;
      EXPECT_FALSE(a.type_identifier) << key;
      EXPECT_FALSE(a.type_object) << key;
    }
    // ... each endpoint's QoS names its data representation explicitly: XCDR1 only. Fast DDS
    // 2.9.1 does not put it into discovery (the observer sees an empty list, which peers read
    // as XCDR1 for @final types); a build that does announce it must announce XCDR1, never more.
    const std::vector<fdds::DataRepresentationId_t> xcdr1{fdds::XCDR_DATA_REPRESENTATION};
    EXPECT_EQ(goal_out.native()->get_qos().representation().m_value, xcdr1);
    EXPECT_EQ(state_in.native()->get_qos().type_consistency().representation.m_value, xcdr1);
    for (const char* key : {"w:uuv/depth_goal", "r:uuv/vehicle_state"}) {
      const auto announced = observer.get(key).representation;
      EXPECT_TRUE(announced.empty() || announced == xcdr1) << key;
    }
    EXPECT_EQ(observer.get("w:uuv/depth_goal").type_name, "uuv::msg::DepthGoal");
    EXPECT_EQ(observer.get("r:uuv/vehicle_state").type_name, "uuv::msg::VehicleState");
    EXPECT_TRUE(observer.get("w:uuv_test/control").type_information)
        << "control: a dynamic type's writer announces type information (else this check proves "
           "nothing)";

    stack.core()->publisher()->delete_datawriter(control);
    sp->delete_topic(control_topic);
  }
  ASSERT_EQ(factory->delete_participant(obs), frtps::types::ReturnCode_t::RETCODE_OK);
}

}  // namespace
