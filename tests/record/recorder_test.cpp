#include "twinsight/record/recorder.hpp"

#include <gtest/gtest.h>

#include <boost/asio/executor_work_guard.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <opencv2/core.hpp>

#include "net/fixtures.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/record/datagram_log.hpp"

namespace twinsight::record {
namespace {
namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(TWINSIGHT_BINARY_DIR) + "/record_test_" + name;
  fs::remove_all(d);
  return d;
}

cv::Mat noise_image(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

RecordingInfo info() {
  RecordingInfo i;
  i.source = "test";
  i.calibration_file = "data/camera/sim_1280x720.yaml";
  i.robot_ids = {1, 2};
  return i;
}

TEST(RecordingConfig, DefaultsAndErrorsNameTheKey) {
  const RecordingConfig d = parse_recording_config(config::Map::load_string("{}", "t.yaml"));
  EXPECT_FALSE(d.enabled);
  EXPECT_EQ(d.every_nth_frame, 1);
  const auto m = config::Map::load_string("recording: {max_size_mb: 0}", "t.yaml");
  try {
    (void)parse_recording_config(m.map("recording"));
    FAIL() << "accepted max_size_mb 0";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("recording.max_size_mb"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_recording_config(
                   config::Map::load_string("recording: {colour: red}", "t.yaml").map("recording")),
               config::ConfigError);
}

TEST(Recorder, WritesASequenceFolderThatLoadsBackExactly) {
  const std::string dir = fresh_dir("roundtrip");
  RecordingConfig cfg;
  std::vector<cv::Mat> images;
  {
    Recorder rec(cfg, dir, info(), Overflow::kWait);
    EXPECT_EQ(rec.state(), RecorderState::kIdle);
    rec.start();
    EXPECT_EQ(rec.state(), RecorderState::kRecording);
    for (int i = 0; i < 5; ++i) {
      images.push_back(noise_image(64, 48, static_cast<unsigned>(i)));
      const FramePose pose{0.1 * i, -0.2, 0.3, 0.61, 0.2999999999, -0.01};
      EXPECT_EQ(rec.offer_frame(Frame{images.back(), 1'000'000'000 + 33'333'333LL * i,
                                      static_cast<std::uint64_t>(100 + i)},
                                pose),
                OfferResult::kQueued);
      const std::vector<std::uint8_t> bytes = {static_cast<std::uint8_t>(i), 0xfe};
      EXPECT_EQ(rec.offer_datagram(bytes, 990'000'000 + 33'333'333LL * i, "127.0.0.1", 17101, 1),
                OfferResult::kQueued);
    }
    rec.stop();
    EXPECT_EQ(rec.state(), RecorderState::kStopped);
    const RecorderCounters c = rec.counters();
    EXPECT_EQ(c.frames_written, 5U);
    EXPECT_EQ(c.datagrams_written, 5U);
    EXPECT_EQ(c.frames_dropped + c.datagrams_dropped, 0U);
    EXPECT_EQ(rec.offer_frame(Frame{images[0], 0, 0}, {}), OfferResult::kNotRecording);
  }
  const dataset::Sequence seq = dataset::load_sequence(dir);
  ASSERT_EQ(seq.frames.size(), 5U);
  for (int i = 0; i < 5; ++i) {
    const auto& f = seq.frames[static_cast<std::size_t>(i)];
    EXPECT_EQ(f.stamp_ns, 1'000'000'000 + 33'333'333LL * i);
    EXPECT_EQ(f.observer_x_m, 0.1 * i);  // exact: written with 17 digits
    EXPECT_EQ(f.cam_pitch_rad, 0.2999999999);
    const cv::Mat back = seq.load_frame(i);
    ASSERT_FALSE(back.empty());
    EXPECT_EQ(cv::norm(back, images[static_cast<std::size_t>(i)], cv::NORM_INF), 0.0);  // lossless
  }
  EXPECT_TRUE(fs::exists(dir + "/camera.yaml"));
  const DatagramLog log = read_datagram_log(dir + "/" + kDatagramLogName);
  ASSERT_EQ(log.datagrams.size(), 5U);
  EXPECT_EQ(log.bad_lines, 0);
  EXPECT_EQ(log.datagrams[3].bytes, (std::vector<std::uint8_t>{3, 0xfe}));
  EXPECT_EQ(log.datagrams[3].recv_ns, 990'000'000 + 33'333'333LL * 3);
  EXPECT_EQ(log.datagrams[3].robot_id, 1);
  std::ifstream meta(dir + "/meta.yaml");
  std::stringstream ss;
  ss << meta.rdbuf();
  EXPECT_NE(ss.str().find("state: stopped"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("frames: 5"), std::string::npos) << ss.str();
  // A second recorder refuses to overwrite the recording.
  EXPECT_THROW({ Recorder again(cfg, dir, info()); }, std::runtime_error);
}

TEST(Recorder, StopsCleanlyAtTheSizeBound) {
  const std::string dir = fresh_dir("full");
  RecordingConfig cfg;
  cfg.max_size_mb = 1.0;  // a 320x240 noise frame is ~230 kB as PNG: 4 fit
  Recorder rec(cfg, dir, info(), Overflow::kWait);
  rec.start();
  int queued = 0;
  for (int i = 0; i < 20; ++i) {
    if (rec.offer_frame(Frame{noise_image(320, 240, static_cast<unsigned>(i)), i, 0}, {}) ==
        OfferResult::kQueued) {
      ++queued;
    }
  }
  rec.stop();
  EXPECT_EQ(rec.state(), RecorderState::kFull);
  const RecorderCounters c = rec.counters();
  EXPECT_GE(c.frames_written, 1U);
  EXPECT_LT(c.frames_written, 20U);
  EXPECT_LE(c.bytes_written, 1024U * 1024U);
  EXPECT_EQ(c.frames_written + c.frames_refused, 20U);
  // On disk: below the bound, and frames.csv lists exactly the images written.
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "meta.yaml") total += e.file_size();
  }
  EXPECT_LE(total, 1024U * 1024U);
  const dataset::Sequence seq = dataset::load_sequence(dir);
  EXPECT_EQ(seq.frames.size(), c.frames_written);
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    EXPECT_FALSE(seq.load_frame(static_cast<int>(i)).empty());
  }
  EXPECT_TRUE(seq.load_frame(static_cast<int>(seq.frames.size())).empty());
  EXPECT_GE(queued, static_cast<int>(c.frames_written));
}

TEST(Recorder, EveryNthFrameAndDropCounting) {
  const std::string dir = fresh_dir("nth");
  RecordingConfig cfg;
  cfg.every_nth_frame = 3;
  cfg.queue_capacity_frames = 1;
  Recorder rec(cfg, dir, info());  // kDrop, as in the daemon
  rec.start();
  const cv::Mat img = noise_image(160, 120, 1);
  int skipped = 0, dropped = 0, queued = 0;
  for (int i = 0; i < 30; ++i) {
    switch (rec.offer_frame(Frame{img, i, static_cast<std::uint64_t>(i)}, {})) {
      case OfferResult::kSkipped: ++skipped; break;
      case OfferResult::kDropped: ++dropped; break;
      case OfferResult::kQueued: ++queued; break;
      case OfferResult::kNotRecording: ADD_FAILURE() << "refused while recording"; break;
    }
  }
  rec.stop();
  EXPECT_EQ(skipped, 20);
  EXPECT_EQ(queued + dropped, 10);
  EXPECT_GE(queued, 1);
  const RecorderCounters c = rec.counters();
  EXPECT_EQ(c.frames_skipped, 20U);
  EXPECT_EQ(c.frames_dropped, static_cast<std::uint64_t>(dropped));
  EXPECT_EQ(c.frames_written, static_cast<std::uint64_t>(queued));
  const dataset::Sequence seq = dataset::load_sequence(dir);
  ASSERT_EQ(seq.frames.size(), static_cast<std::size_t>(queued));
  for (const auto& f : seq.frames) EXPECT_EQ(f.stamp_ns % 3, 0);  // frames 0, 3, 6, ...
}

// The daemon's path: the receiver's tap on a real loopback socket feeds the recorder.
TEST(Recorder, RecordsWhatTheHeadingReceiverGetsOnLoopback) {
  namespace asio = boost::asio;
  const std::string dir = fresh_dir("tap");
  Recorder rec(RecordingConfig{}, dir, info());
  rec.start();
  asio::io_context io;
  auto guard = asio::make_work_guard(io);
  asio::io_context sender_io;
  net::NimbroSender robot(sender_io, "127.0.0.1", 0);
  net::NimbroSender stranger(sender_io, "127.0.0.1", 0);
  net::HeadingReceiverConfig rc;
  rc.bind_address = "127.0.0.1";
  rc.port = 0;
  rc.robots = {{3, "127.0.0.1", robot.local_endpoint().port()}};
  net::HeadingReceiver rx(io, rc);
  rx.set_datagram_tap([&rec](std::span<const std::uint8_t> b, TimeNs t,
                             const asio::ip::udp::endpoint& from, int id) {
    (void)rec.offer_datagram(b, t, from.address().to_string(), from.port(), id);
  });
  rx.start();
  std::thread net_thread([&] { io.run(); });
  const auto dgs = net::testing::fixture_datagrams("robot_heading_bz2");
  const std::vector<std::vector<std::uint8_t>> sent(dgs.begin(), dgs.begin() + 20);
  ASSERT_TRUE(robot.send(sent, rx.local_endpoint()).is_ok());
  ASSERT_TRUE(stranger.send({dgs[0]}, rx.local_endpoint()).is_ok());
  for (int i = 0; i < 2000 && rx.counters().datagrams < 21; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // hang guard, not a timing check
  }
  rx.stop();
  guard.reset();
  net_thread.join();
  rec.stop();
  ASSERT_EQ(rx.counters().datagrams, 21U);
  const DatagramLog log = read_datagram_log(dir + "/" + kDatagramLogName);
  ASSERT_EQ(log.datagrams.size(), 21U);
  int from_robot = 0, unknown = 0;
  for (const auto& d : log.datagrams) {
    if (d.robot_id == 3) {
      EXPECT_EQ(d.bytes, sent[static_cast<std::size_t>(from_robot)]);
      EXPECT_EQ(d.src_port, robot.local_endpoint().port());
      ++from_robot;
    } else {
      EXPECT_EQ(d.robot_id, -1);
      ++unknown;
    }
    EXPECT_GT(d.recv_ns, 0);
  }
  EXPECT_EQ(from_robot, 20);
  EXPECT_EQ(unknown, 1);
  // Decoded like the receiver did: the same 20 headings.
  std::vector<net::HeadingUpdate> got;
  rx.drain(got);
  const auto decoded = decode_datagrams(log.datagrams, {});
  ASSERT_EQ(decoded.size(), got.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(decoded[i].recv_stamp_ns, got[i].recv_ns);
    EXPECT_EQ(decoded[i].heading_rad, got[i].heading_rad);
    EXPECT_EQ(decoded[i].sender_stamp_ns, got[i].sender_stamp_ns);
  }
}

}  // namespace
}  // namespace twinsight::record
