// The observer-state receiver over real loopback UDP: the real sender's JointState captures,
// the TWOS datagram, RobotHeading, malformed data and an unknown sender.
#include "twinsight/net/observer_receiver.hpp"

#include <gtest/gtest.h>


#include "net/fixtures.hpp"
#include "net/udp_test_util.hpp"
#include "twinsight/net/joint_state.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/observer_datagram.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {
namespace {

namespace asio = boost::asio;
using testing::NetworkThread;
using testing::wait_for;

ObserverConfig loopback_config(int sender_port) {
  ObserverConfig c;
  c.mode = ObserverMode::kState;
  c.port = 0;
  c.senders = {{"127.0.0.1", sender_port}};
  return c;
}

TEST(ObserverReceiver, RealJointStateCapturesOverLoopbackFillTheStore) {
  asio::io_context send_io;
  NimbroSender plain(send_io, "127.0.0.1", 0);  // one real sender per capture, as recorded
  NimbroSender bz2(send_io, "127.0.0.1", 0);
  NimbroSender stranger(send_io, "127.0.0.1", 0);
  ObserverStore store;
  NetworkThread net;
  net.start();
  ObserverConfig cfg = loopback_config(plain.local_endpoint().port());
  cfg.senders.push_back({"127.0.0.1", bz2.local_endpoint().port()});
  ObserverReceiver rx(net.io(), cfg, store);
  rx.start();
  const auto to = rx.local_endpoint();
  const auto a = testing::fixture_datagrams("joint_state_plain");
  const auto b = testing::fixture_datagrams("joint_state_bz2");
  ASSERT_EQ(a.size(), 150U);
  ASSERT_EQ(b.size(), 150U);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(plain.send({a[i]}, to).is_ok());
    ASSERT_TRUE(bz2.send({b[i]}, to).is_ok());
    // Let the network thread keep up (loopback drops what overflows the socket buffer).
    if (i % 16 == 15) {
      ASSERT_TRUE(wait_for([&] { return rx.counters().datagrams == 2 * (i + 1); }));
    }
  }
  ASSERT_TRUE(stranger.send({a.front()}, to).is_ok());
  ASSERT_TRUE(wait_for([&] { return rx.counters().datagrams == 301; }));
  const ObserverReceiverCounters c = rx.counters();
  EXPECT_EQ(c.unknown_sender, 1U);
  EXPECT_EQ(c.bad_total(), 0U);
  EXPECT_EQ(c.joint_states, 300U);
  // Both captures publish the same stamps: the second copy of each is a duplicate.
  const ObserverStoreCounters sc = store.counters();
  EXPECT_EQ(sc.of(ObserverInput::kHeadJoints).added, 150U);
  EXPECT_EQ(sc.of(ObserverInput::kHeadJoints).duplicates, 150U);
}

TEST(ObserverReceiver, TwosDatagramFeedsJointsTrunkAndFieldPose) {
  asio::io_context send_io;
  NimbroSender motion(send_io, "127.0.0.1", 0);
  ObserverStore store;
  NetworkThread net;
  net.start();
  ObserverReceiver rx(net.io(), loopback_config(0), store);  // port 0: any port
  rx.start();
  ObserverDatagram d;
  d.seq = 1;
  d.stamp_ns = 50'000'000'000;
  d.head_pan_rad = 0.5;
  d.head_tilt_rad = 0.25;
  d.has_trunk = true;
  d.trunk_pitch_rad = 0.125;
  d.has_field_pose = true;
  d.field_x_m = 1.5;
  d.field_y_m = -2.0;
  d.field_theta_rad = 0.75;
  auto bad = encode_observer_datagram(d);
  bad[21] ^= 1;  // checksum no longer matches
  ASSERT_TRUE(motion.send({encode_observer_datagram(d), bad, {'T', 'W', 'O', 'S'}},
                          rx.local_endpoint()).is_ok());
  ASSERT_TRUE(wait_for([&] { return rx.counters().datagrams == 3; }));
  EXPECT_EQ(rx.counters().observer_datagrams, 1U);
  EXPECT_EQ(rx.counters().bad_observer_datagram, 2U);
  const TimeNs recv = store.counters().of(ObserverInput::kFieldPose).last_recv_ns;
  const ObserverSample s = store.sample_at(recv);
  ASSERT_EQ(s.of(ObserverInput::kHeadJoints), InputStatus::kFresh);
  ASSERT_EQ(s.of(ObserverInput::kTrunk), InputStatus::kFresh);
  ASSERT_EQ(s.of(ObserverInput::kFieldPose), InputStatus::kFresh);
  EXPECT_EQ(s.of(ObserverInput::kHeading), InputStatus::kMissing);
  EXPECT_FLOAT_EQ(static_cast<float>(s.values.pan_rad), 0.5F);
  EXPECT_FLOAT_EQ(static_cast<float>(s.values.trunk_pitch_rad), 0.125F);
  EXPECT_FLOAT_EQ(static_cast<float>(s.values.field_x_m), 1.5F);
}

TEST(ObserverReceiver, RobotHeadingAndMalformedNimbroAreHandledApart) {
  asio::io_context send_io;
  NimbroSender motion(send_io, "127.0.0.1", 0);
  ObserverStore store;
  NetworkThread net;
  net.start();
  ObserverConfig cfg = loopback_config(0);
  cfg.pan_joint = "head_yaw";  // the captures call it neck_yaw: counted as missing_joint
  ObserverReceiver rx(net.io(), cfg, store);
  rx.start();
  RobotHeadingMsg h;
  h.stamp_sec = 10;
  h.heading = 1.25F;
  const auto heading = encode_message(make_robot_heading_message(h, 0, 1, true));
  JointStateMsg js;
  js.name = {"neck_yaw", "head_pitch"};
  js.position = {0.1, 0.2};
  const auto joints = encode_message(make_joint_state_message(js, 1, 1));
  auto broken = make_joint_state_message(js, 2, 2);
  broken.payload.resize(10);  // not a JointState any more
  const std::vector<std::uint8_t> junk(3, 0xAB);
  ASSERT_TRUE(motion.send({heading[0], joints[0], encode_message(broken)[0], junk},
                          rx.local_endpoint()).is_ok());
  ASSERT_TRUE(wait_for([&] { return rx.counters().datagrams == 4; }));
  const ObserverReceiverCounters c = rx.counters();
  EXPECT_EQ(c.headings, 1U);
  EXPECT_EQ(c.missing_joint, 1U);
  EXPECT_EQ(c.bad_joint_state, 1U);
  EXPECT_EQ(c.bad_nimbro, 1U);
  EXPECT_EQ(c.bad_total(), 3U);
  const ObserverSample s = store.sample_at(store.counters().of(ObserverInput::kHeading).last_recv_ns);
  ASSERT_EQ(s.of(ObserverInput::kHeading), InputStatus::kFresh);
  EXPECT_FLOAT_EQ(static_cast<float>(s.values.heading_rad), 1.25F);
  EXPECT_EQ(s.of(ObserverInput::kHeadJoints), InputStatus::kMissing);
}

TEST(ObserverReceiver, ConfigErrorsNameTheKeyPath) {
  const auto parse = [](const std::string& yaml) {
    return parse_observer_config(config::Map::load_string(yaml, "t.yaml").map("observer"));
  };
  EXPECT_EQ(parse("observer: {mode: state, port: 0}\n").mode, ObserverMode::kState);
  const std::pair<const char*, const char*> bad[] = {
      {"observer: {mode: walking}\n", "observer.mode"},
      {"observer: {port: 70000}\n", "observer.port"},
      {"observer: {own_robot_id: -2}\n", "observer.own_robot_id"},
      {"observer: {senders: [{address: nowhere}]}\n", "observer.senders[0].address"},
      {"observer: {senders: [{port: 3}]}\n", "observer.senders[0].address"},
      {"observer: {store: {stale_after_ms: 0}}\n", "observer.store.stale_after_ms"},
      {"observer: {pan_joint: ''}\n", "observer.pan_joint"},
      {"observer: {bogus: 1}\n", "observer.bogus"},
  };
  for (const auto& [yaml, key] : bad) {
    try {
      (void)parse(yaml);
      ADD_FAILURE() << yaml;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace twinsight::net
