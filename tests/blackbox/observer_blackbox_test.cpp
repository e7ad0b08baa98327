// Black box: a walking observer's state over real loopback UDP into a running twinsightd.
// Real JointState datagrams (the NimbRo transport), the TWOS datagram and RobotHeading go in;
// the daemon's authenticated pose packets (wire v2) must show each input fresh, the field
// frame and the sent field pose; malformed datagrams are counted; once the inputs stop they
// turn stale and the static camera is flagged, and the daemon keeps streaming and stops
// cleanly. Times are only hang guards.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <signal.h>
#include <string>
#include <thread>
#include <vector>

#include "blackbox/proc.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/joint_state.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/observer_datagram.hpp"
#include "twinsight/net/robot_heading.hpp"
#include "twinsight/pose/pose_receiver.hpp"

namespace {
namespace fs = std::filesystem;
namespace asio = boost::asio;
using namespace twinsight;
using blackbox::Proc;
using Clock = std::chrono::steady_clock;

/// The newest pose packet from the daemon, received on its own network thread.
class Listener {
 public:
  Listener(int port, const std::string& key_file)
      : guard_(asio::make_work_guard(io_)),
        rx_(io_, {"239.255.43.21", port, "127.0.0.1"}, pose::load_team_key(key_file),
            [this](const pose::PosePacket& p, const std::string&) {
              const std::lock_guard<std::mutex> lock(mutex_);
              latest_ = p;
              ++count_;
            }) {}
  Status open() {
    const Status s = rx_.open();
    thread_ = std::thread([this] { io_.run(); });
    return s;
  }
  ~Listener() {
    asio::post(io_, [this] { rx_.close(); });
    guard_.reset();
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }
  /// Waits (hang guard 60 s) for a packet received after this call that satisfies `ok`.
  std::optional<pose::PosePacket> wait(const std::function<bool(const pose::PosePacket&)>& ok,
                                       const std::function<void()>& between = {}) {
    std::uint64_t seen = count();
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline) {
      if (between) between();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const std::lock_guard<std::mutex> lock(mutex_);
      if (count_ == seen || !latest_) continue;
      seen = count_;
      if (ok(*latest_)) return latest_;
    }
    return std::nullopt;
  }
  std::uint64_t count() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> guard_;
  pose::PoseReceiver rx_;
  std::thread thread_;
  std::mutex mutex_;
  std::optional<pose::PosePacket> latest_;
  std::uint64_t count_ = 0;
};

pose::InputState state(const pose::PosePacket& p, pose::ObserverInputBit b) {
  return pose::input_state(p.inputs, b);
}

/// The robot's motion stack: JointState over NimbRo, TWOS, RobotHeading, stamped now.
class MotionStack {
 public:
  explicit MotionStack(int port) : nimbro_(io_, "127.0.0.1", 0), to_(asio::ip::make_address("127.0.0.1"), static_cast<std::uint16_t>(port)) {}
  void send_all(double pan, double tilt, double field_x_m = -2.5) {
    const TimeNs now = monotonic_now();
    net::JointStateMsg js;
    js.seq = ++n_;
    js.stamp_sec = static_cast<std::uint32_t>(now / 1'000'000'000);
    js.stamp_nsec = static_cast<std::uint32_t>(now % 1'000'000'000);
    js.frame_id = "base_link";
    js.name = {"neck_yaw", "head_pitch"};
    js.position = {pan, tilt};
    (void)nimbro_.send(encode_message(net::make_joint_state_message(js, msg_id_++, static_cast<std::uint16_t>(n_), n_ % 2 == 0)), to_);
    net::RobotHeadingMsg h;
    h.stamp_sec = js.stamp_sec;
    h.stamp_nsec = js.stamp_nsec;
    h.heading = 1.0F;
    (void)nimbro_.send(encode_message(net::make_robot_heading_message(h, msg_id_++, static_cast<std::uint16_t>(n_))), to_);
    net::ObserverDatagram d;
    d.seq = n_;
    d.stamp_ns = now;
    d.head_pan_rad = pan;
    d.head_tilt_rad = tilt;
    d.has_trunk = true;
    d.trunk_pitch_rad = 0.05;
    d.has_field_pose = true;
    d.field_x_m = field_x_m;
    d.field_y_m = 1.25;
    d.field_theta_rad = 0.5;
    d.has_field_cov = true;
    d.field_cov = {0.04, 0.0, 0.0, 0.09, 0.0, 0.01};
    (void)nimbro_.send({encode_observer_datagram(d)}, to_);
  }
  /// One of each kind of malformed datagram; returns how many were sent.
  int send_malformed() {
    net::ObserverDatagram d;
    d.stamp_ns = monotonic_now();
    auto bad_crc = encode_observer_datagram(d);
    bad_crc[20] ^= 0x55;
    d.head_pan_rad = std::nan("");  // valid framing and CRC, NaN value
    const auto nan_pan = encode_observer_datagram(d);
    net::JointStateMsg js;
    js.name = {"neck_yaw", "head_pitch"};
    js.position = {0.1, 0.2};
    auto broken = net::make_joint_state_message(js, msg_id_++, static_cast<std::uint16_t>(++n_));
    broken.payload.resize(7);
    const std::vector<std::vector<std::uint8_t>> bad = {
        bad_crc, nan_pan, encode_message(broken)[0], std::vector<std::uint8_t>(5, 0xEE),
        {'T', 'W', 'O', 'S', 9}};
    (void)nimbro_.send(bad, to_);
    return static_cast<int>(bad.size());
  }

 private:
  asio::io_context io_;
  net::NimbroSender nimbro_;
  asio::ip::udp::endpoint to_;
  std::uint32_t n_ = 0;
  std::uint16_t msg_id_ = 0;
};

class ObserverBlackbox : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("twinsight_obs_bb_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    key_ = (dir_ / "team.key").string();
    std::ofstream(key_) << "00112233445566778899aabbccddeeff0011223344556677\n";
    fs::permissions(key_, fs::perms::owner_read | fs::perms::owner_write,
                    fs::perm_options::replace);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string config(int pose_port, int observer_port) const {
    const std::string path = (dir_ / "walk.yaml").string();
    std::ofstream(path)
        << "source:\n  uri: \"gst:videotestsrc is-live=true ! "
           "video/x-raw,width=320,height=240,framerate=30/1 ! videoconvert ! appsink "
           "max-buffers=2 drop=true\"\n"
           "logging:\n  status_period_s: 0.5\n"
           "heading_receiver:\n  robots: []\n"
           "pose_output:\n  enabled: true\n  port: " << pose_port << "\n  key_file: " << key_ << "\n"
           "observer:\n  mode: state\n  port: " << observer_port << "\n"
           "  senders: [{address: 127.0.0.1, port: 0}]\n"
           "  store: {stale_after_ms: 300}\n";
    return path;
  }
  fs::path dir_;
  std::string key_;
};

TEST_F(ObserverBlackbox, JointStateAndTwosMoveThePoseStaleAndMalformedAreFlagged) {
  const int pose_port = blackbox::test_port(18200, 0);
  const int obs_port = blackbox::test_port(18200, 1);
  Listener listen(pose_port, key_);
  ASSERT_TRUE(listen.open().is_ok());
  Proc d({TWINSIGHTD_PATH, "--config", config(pose_port, obs_port)});
  ASSERT_NE(d.wait_for("observer state on 127.0.0.1:" + std::to_string(obs_port), 60),
            std::string::npos)
      << d.output();

  // Nothing received yet: every input missing, static camera, egocentric only.
  const auto before = listen.wait([](const pose::PosePacket&) { return true; },
                                  [&] { d.pump(0.01); });
  ASSERT_TRUE(before.has_value()) << d.output();
  EXPECT_EQ(before->version, pose::kWireVersion);
  EXPECT_EQ(state(*before, pose::ObserverInputBit::kHeadJoints), pose::InputState::kMissing);
  EXPECT_NE(before->inputs & pose::kInputsStaticCamera, 0);
  EXPECT_EQ(before->frame, pose::PoseFrame::kEgocentric);

  // The motion stack streams its state: the packets follow it.
  MotionStack stack(obs_port);
  int malformed = 0;
  const auto fresh = listen.wait(
      [](const pose::PosePacket& p) {
        return state(p, pose::ObserverInputBit::kHeadJoints) == pose::InputState::kFresh &&
               state(p, pose::ObserverInputBit::kHeading) == pose::InputState::kFresh &&
               state(p, pose::ObserverInputBit::kFieldPose) == pose::InputState::kFresh &&
               state(p, pose::ObserverInputBit::kTrunk) == pose::InputState::kFresh;
      },
      [&] {
        stack.send_all(0.3, 0.4);
        if (malformed < 20) malformed += stack.send_malformed();
        d.pump(0.01);
      });
  ASSERT_TRUE(fresh.has_value()) << d.output();
  EXPECT_EQ(fresh->inputs & pose::kInputsStaticCamera, 0);  // the chain's camera
  EXPECT_EQ(fresh->frame, pose::PoseFrame::kField);
  EXPECT_TRUE(fresh->flags & pose::kObserverPoseKnown);
  EXPECT_FLOAT_EQ(fresh->observer_field_x_m, -2.5F);
  EXPECT_FLOAT_EQ(fresh->observer_field_y_m, 1.25F);
  EXPECT_FLOAT_EQ(fresh->observer_field_heading_rad, 0.5F);
  EXPECT_FLOAT_EQ(fresh->observer_cov_xx_m2, 0.04F);
  EXPECT_FLOAT_EQ(fresh->observer_cov_theta_rad2, 0.01F);

  // The robot walks: the next packets carry its new field pose.
  const auto moved = listen.wait(
      [](const pose::PosePacket& p) {
        return p.frame == pose::PoseFrame::kField && p.observer_field_x_m == 1.0F;
      },
      [&] {
        stack.send_all(-0.3, 0.2, 1.0);
        d.pump(0.01);
      });
  ASSERT_TRUE(moved.has_value()) << d.output();
  EXPECT_EQ(moved->inputs & pose::kInputsStaticCamera, 0);

  // The motion stack goes silent: inputs turn stale, the static camera is flagged, and the
  // daemon keeps streaming.
  const auto stale = listen.wait(
      [](const pose::PosePacket& p) {
        return state(p, pose::ObserverInputBit::kHeadJoints) == pose::InputState::kStale &&
               state(p, pose::ObserverInputBit::kFieldPose) == pose::InputState::kStale;
      },
      [&] { d.pump(0.01); });
  ASSERT_TRUE(stale.has_value()) << d.output();
  EXPECT_NE(stale->inputs & pose::kInputsStaticCamera, 0);
  EXPECT_EQ(stale->frame, pose::PoseFrame::kEgocentric);
  const std::uint64_t after = listen.count();
  ASSERT_TRUE(listen.wait([](const pose::PosePacket&) { return true; }, [&] { d.pump(0.01); }));
  EXPECT_GT(listen.count(), after);  // not frozen

  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(30), 0) << d.output();
  const std::string out = d.output();
  const std::size_t fin = out.find("final status (");
  ASSERT_NE(fin, std::string::npos) << out;
  const std::string line = out.substr(fin, out.find('\n', fin) - fin);
  std::printf("%s\n", line.c_str());
  EXPECT_NE(line.find(" observer[heading=stale head_joints=stale trunk=stale field_pose=stale"),
            std::string::npos)
      << line;
  EXPECT_GE(blackbox::field(line, " bad="), malformed) << line;
  EXPECT_GT(blackbox::field(line, " stale_frames="), -1.0) << line;
  EXPECT_NE(out.find("bad observer datagram: bad_checksum"), std::string::npos) << out;
}

}  // namespace
