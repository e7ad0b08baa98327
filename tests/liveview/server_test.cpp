// The live view server over real loopback sockets, fed by a real producer
// thread standing in for the pipeline thread. Time limits are only hang guards.
#include "twinsight/liveview/server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "liveview/http_client.hpp"

namespace twinsight::liveview {
namespace {
using namespace std::chrono_literals;
using testing::get;
using testing::raw_request;
using testing::StreamReader;
using testing::TcpClient;

LiveViewConfig test_config() {
  LiveViewConfig c;
  c.enabled = true;
  c.port = 0;
  c.max_fps = 60;
  c.thread_nice = 0;
  return c;
}

/// One synthetic result: a detection with a foot point.
pipeline::FrameOutput one_detection() {
  pipeline::FrameOutput out;
  Observation o;
  o.box = {100, 100, 40, 80};
  o.foot_status = FootStatus::kSegmented;
  o.foot_px = {120, 180};
  o.ground_status = GroundStatus::kValid;
  o.ground_xy_m = {2.0, 0.0};
  out.observations.push_back(o);
  return out;
}

/// Stands in for the pipeline thread: offers a frame every period until stopped.
class Producer {
 public:
  Producer(LiveViewServer& s, cv::Mat frame, std::chrono::milliseconds period = 5ms)
      : thread_([this, &s, frame, period] {
          const pipeline::FrameOutput out = one_detection();
          std::uint64_t seq = 0;
          while (!stop_.load()) {
            const OfferResult r = s.offer(frame, out, seq++);
            if (r == OfferResult::kAccepted || r == OfferResult::kReplaced) accepted_.fetch_add(1);
            offers_.fetch_add(1);
            std::this_thread::sleep_for(period);
          }
        }) {}
  ~Producer() {
    stop_.store(true);
    thread_.join();
  }
  [[nodiscard]] std::uint64_t offers() const { return offers_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> offers_{0}, accepted_{0};
  std::thread thread_;
};

const cv::Mat kFrame(480, 640, CV_8UC3, cv::Scalar(40, 140, 40));

/// Waits (hang guard only) until `pred` holds.
template <typename Pred>
bool eventually(Pred pred, std::chrono::seconds limit = 20s) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(LiveViewServer, IndexIsTheHtmlPageWithTheStream) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  ASSERT_GT(s.port(), 0);
  EXPECT_EQ(s.url(), "http://127.0.0.1:" + std::to_string(s.port()) + "/");
  const auto r = get(s.port(), "/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->headers.at("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(r->body.find("<img id=\"view\""), std::string::npos);
  EXPECT_NE(r->body.find("img.src = withToken(\"/stream.mjpg\")"), std::string::npos);
  EXPECT_NE(r->body.find("withToken(\"/status.json\")"), std::string::npos);
  EXPECT_NE(r->body.find("<table id=\"robots\">"), std::string::npos);  // the robot panel
  EXPECT_EQ(r->body, index_html());
  EXPECT_EQ(s.access().source, TokenSource::kNone);  // loopback: open
}

// Bound beyond loopback (the wildcard; the test reaches it over loopback), every path wants
// the token generated at start; real HTTP, each refusal counted.
TEST(LiveViewServer, BeyondLoopbackEveryRequestNeedsTheGeneratedToken) {
  LiveViewConfig c = test_config();
  c.bind_address = "0.0.0.0";
  c.frame_wait_s = 0.2;
  LiveViewServer s(c, 0.0);
  ASSERT_TRUE(s.start().is_ok());
  ASSERT_EQ(s.access().source, TokenSource::kGenerated);
  const std::string token = s.access().token;
  ASSERT_TRUE(is_valid_token(token));
  std::uint64_t refused = 0;
  for (const char* path : {"/", "/status.json", "/frame.jpg", "/stream.mjpg", "/nope"}) {
    const auto r = get(s.port(), path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 403) << path;
    EXPECT_NE(r->body.find("forbidden: no access token"), std::string::npos) << r->body;
    ++refused;
  }
  const auto wrong = get(s.port(), "/status.json?token=0123456789abcdef0123456789abcdef");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 403);
  EXPECT_NE(wrong->body.find("wrong access token"), std::string::npos) << wrong->body;
  ++refused;
  const auto page = get(s.port(), "/?token=" + token);
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, index_html());
  const auto status = get(s.port(), "/status.json?retry=1&token=" + token);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  EXPECT_NE(status->body.find("\"forbidden\":" + std::to_string(refused)), std::string::npos)
      << status->body;
  const auto bearer = raw_request(s.port(),
                                  "GET /status.json HTTP/1.1\r\nHost: x\r\n"
                                  "Authorization: Bearer " +
                                      token + "\r\nConnection: close\r\n\r\n");
  ASSERT_TRUE(bearer);
  EXPECT_EQ(bearer->status, 200);
  const auto nope = get(s.port(), "/nope?token=" + token);  // past the gate: the usual 404
  ASSERT_TRUE(nope);
  EXPECT_EQ(nope->status, 404);
  EXPECT_EQ(s.counters().forbidden, refused);
}

TEST(LiveViewServer, AConfiguredTokenIsRequiredEvenOnLoopback) {
  LiveViewConfig c = test_config();
  c.access_token = "our-team-live-view-1";
  LiveViewServer s(c, 0.0);
  ASSERT_TRUE(s.start().is_ok());
  EXPECT_EQ(s.access().source, TokenSource::kConfigured);
  const auto no = get(s.port(), "/status.json");
  ASSERT_TRUE(no);
  EXPECT_EQ(no->status, 403);
  const auto yes = get(s.port(), "/status.json?token=our-team-live-view-1");
  ASSERT_TRUE(yes);
  EXPECT_EQ(yes->status, 200);
  EXPECT_EQ(s.counters().forbidden, 1U);
}

TEST(LiveViewServer, FrameJpgIsTheAnnotatedFrame) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  s.set_status_line("status: test line");
  Producer p(s, kFrame);
  const auto r = get(s.port(), "/frame.jpg");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->headers.at("content-type"), "image/jpeg");
  const std::vector<uchar> bytes(r->body.begin(), r->body.end());
  const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), kFrame.size());
  // The header strip is darkened; the middle of the field is the frame's green.
  const cv::Vec3b header = img.at<cv::Vec3b>(2, 630);
  const cv::Vec3b field = img.at<cv::Vec3b>(300, 50);
  EXPECT_LT(header[1], 80);
  EXPECT_NEAR(field[1], 140, 8);
  EXPECT_NEAR(field[2], 40, 8);
  EXPECT_GE(s.counters().rendered, 1U);
  EXPECT_GE(s.counters().parts_sent, 1U);
}

TEST(LiveViewServer, LargeFramesAreDownscaledToMaxWidth) {
  LiveViewConfig c = test_config();
  c.max_width_px = 320;
  LiveViewServer s(c, 0.0);
  ASSERT_TRUE(s.start().is_ok());
  Producer p(s, kFrame);
  const auto r = get(s.port(), "/frame.jpg");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const cv::Mat img =
      cv::imdecode(std::vector<uchar>(r->body.begin(), r->body.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(img.size(), cv::Size(320, 240));
}

TEST(LiveViewServer, FrameJpgWithoutAPipelineTimesOutWith503) {
  LiveViewConfig c = test_config();
  c.frame_wait_s = 0.3;
  LiveViewServer s(c, 0.0);
  ASSERT_TRUE(s.start().is_ok());
  const auto r = get(s.port(), "/frame.jpg");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_NE(r->body.find("no frame from the pipeline within 0.3 s"), std::string::npos);
  EXPECT_EQ(s.counters().frame_timeouts, 1U);
  // Nobody waits any more: the pipeline is not asked for frames.
  EXPECT_EQ(s.offer(kFrame, {}, 0), OfferResult::kNoClient);
}

TEST(LiveViewServer, StreamYieldsSuccessiveJpegParts) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  Producer p(s, kFrame);
  StreamReader st(s.port());
  ASSERT_TRUE(st.open());
  EXPECT_EQ(st.head().status, 200);
  EXPECT_EQ(st.head().headers.at("content-type"),
            "multipart/x-mixed-replace; boundary=twinsightframe");
  long long last_seq = -1;
  for (int i = 0; i < 3; ++i) {
    const auto part = st.next_part("twinsightframe");
    ASSERT_TRUE(part) << "part " << i;
    const cv::Mat img =
        cv::imdecode(std::vector<uchar>(part->first.begin(), part->first.end()), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << "part " << i;
    EXPECT_EQ(img.size(), kFrame.size());
    EXPECT_GT(part->second, last_seq);
    last_seq = part->second;
  }
  EXPECT_EQ(s.counters().streams_now, 1U);
}

TEST(LiveViewServer, UnknownPathsMethodsAndGarbageGetErrors) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  const auto nf = get(s.port(), "/nope");
  ASSERT_TRUE(nf);
  EXPECT_EQ(nf->status, 404);
  EXPECT_NE(nf->body.find("/nope"), std::string::npos);
  const auto post = raw_request(
      s.port(), "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nConnection: close\r\n\r\nhi");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->headers.at("allow"), "GET");
  const auto garbage = raw_request(s.port(), "HELLO THERE\r\n\r\n");
  ASSERT_TRUE(garbage);
  EXPECT_EQ(garbage->status, 400);
  const auto huge =
      raw_request(s.port(), "GET / HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 400);
  // The server still serves afterwards.
  const auto ok = get(s.port(), "/status.json?x=1");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  const LiveViewCounters k = s.counters();
  EXPECT_EQ(k.not_found, 1U);
  EXPECT_EQ(k.bad_requests, 3U);
}

TEST(LiveViewServer, KeepAliveServesSeveralRequestsOnOneConnection) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  TcpClient c(s.port());
  ASSERT_TRUE(c.connected());
  ASSERT_TRUE(
      c.send_all("GET /status.json HTTP/1.1\r\nHost: x\r\n\r\n"
                 "GET /nope HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  c.read_to_eof();
  EXPECT_NE(c.buf().find("HTTP/1.1 200 OK"), std::string::npos) << c.buf();
  EXPECT_NE(c.buf().find("HTTP/1.1 404 Not Found"), std::string::npos) << c.buf();
}

TEST(LiveViewServer, StatusJsonHasCountersAndTheEscapedStatusLine) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  s.set_status_line("status: src=\"sim\" a\\b");
  const auto r = get(s.port(), "/status.json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->headers.at("content-type"), "application/json");
  EXPECT_NE(r->body.find(R"("status_line":"status: src=\"sim\" a\\b")"), std::string::npos)
      << r->body;
  for (const char* key : {"\"clients\":", "\"frames_served\":", "\"frames_skipped_rate\":",
                          "\"frames_skipped_slow_client\":", "\"frames_rendered\":"}) {
    EXPECT_NE(r->body.find(key), std::string::npos) << key << " in " << r->body;
  }
  s.set_status_line("a\"b\\c\nd\x01 \xff");  // controls too, and a byte that is not UTF-8
  const auto controls = get(s.port(), "/status.json");
  ASSERT_TRUE(controls);
  EXPECT_EQ(controls->status, 200);
  EXPECT_NE(controls->body.find("\"status_line\":\"a\\\"b\\\\c\\nd\\u0001 \xEF\xBF\xBD\"}"),
            std::string::npos)
      << controls->body;
}

TEST(LiveViewServer, StatusJsonCarriesTheDaemonsFigures) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  s.set_status_line("status: x", R"({"heading_streams":[{"robot_id":1,"state":"stale"}]})");
  const auto r = get(s.port(), "/status.json");
  ASSERT_TRUE(r);
  EXPECT_NE(r->body.find(R"("daemon":{"heading_streams":[{"robot_id":1,"state":"stale"}]})"),
            std::string::npos)
      << r->body;
  s.set_status_line("status: y");  // no figures: no member
  const auto r2 = get(s.port(), "/status.json");
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->body.find("\"daemon\""), std::string::npos) << r2->body;
  s.set_status_line("status: z", R"({"heading_streams":[)");  // not JSON: left out
  const auto r3 = get(s.port(), "/status.json");
  ASSERT_TRUE(r3);
  EXPECT_EQ(r3->body.find("\"daemon\""), std::string::npos) << r3->body;
  EXPECT_NE(r3->body.find(R"("status_line":"status: z")"), std::string::npos) << r3->body;
}

TEST(LiveViewServer, PipelineCopiesNothingWithoutClientsAndRespectsMaxFps) {
  LiveViewConfig c = test_config();
  c.max_fps = 0.01;  // one frame per 87.5 s at most
  LiveViewServer s(c, 0.0);
  EXPECT_EQ(s.offer(kFrame, {}, 0), OfferResult::kNotRunning);
  ASSERT_TRUE(s.start().is_ok());
  EXPECT_EQ(s.offer(kFrame, {}, 1), OfferResult::kNoClient);
  StreamReader st(s.port());
  ASSERT_TRUE(st.open());
  ASSERT_TRUE(eventually([&] { return s.counters().streams_now == 1; }));
  EXPECT_EQ(s.offer(kFrame, {}, 2), OfferResult::kAccepted);
  EXPECT_EQ(s.offer(kFrame, {}, 3), OfferResult::kRateLimited);
  EXPECT_EQ(s.offer(kFrame, {}, 4), OfferResult::kRateLimited);
  const auto part = st.next_part("twinsightframe");
  ASSERT_TRUE(part);
  EXPECT_EQ(part->second, 2);
  const LiveViewCounters k = s.counters();
  EXPECT_EQ(k.skipped_no_client, 1U);
  EXPECT_EQ(k.skipped_rate, 2U);
  EXPECT_EQ(k.accepted, 1U);
}

TEST(LiveViewServer, AClientThatStopsReadingBlocksNeitherThePipelineNorOthers) {
  LiveViewConfig c = test_config();
  // Long enough for the reading client to take a frame on a loaded machine;
  // the stuck one stops reading for good and is dropped after it.
  c.client_timeout_s = 2.0;
  LiveViewServer s(c, 0.0);
  ASSERT_TRUE(s.start().is_ok());
  // Noise compresses badly: big JPEGs fill the stuck client's socket buffers fast.
  cv::Mat noise(480, 640, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  Producer p(s, noise, 2ms);
  StreamReader stuck(s.port(), 4096);
  ASSERT_TRUE(stuck.open());  // reads the head, then nothing more
  StreamReader live(s.port());
  ASSERT_TRUE(live.open());
  const std::uint64_t offers_before = p.offers();
  // The live client keeps getting frames until the stuck one is dropped after
  // client_timeout_s; the pipeline keeps offering all along.
  int parts = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (parts < 10 || s.counters().client_timeouts == 0) {
    ASSERT_TRUE(live.next_part("twinsightframe")) << "part " << parts << ": " << s.summary();
    ++parts;
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << s.summary();
  }
  EXPECT_EQ(s.counters().client_timeouts, 1U) << s.summary();
  EXPECT_GT(p.offers(), offers_before + 10);
  EXPECT_TRUE(live.next_part("twinsightframe"));
  const LiveViewCounters k = s.counters();
  EXPECT_EQ(k.streams_now, 1U) << s.summary();
  EXPECT_GT(k.parts_skipped, 0U) << s.summary();
}

TEST(LiveViewServer, ConnectionsBeyondMaxClientsGet503) {
  LiveViewConfig c = test_config();
  c.max_clients = 1;
  LiveViewServer s(c, 0.0);
  ASSERT_TRUE(s.start().is_ok());
  StreamReader st(s.port());
  ASSERT_TRUE(st.open());
  const auto r = get(s.port(), "/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_NE(r->body.find("max_clients (1)"), std::string::npos);
  EXPECT_EQ(s.counters().rejected_busy, 1U);
}

TEST(LiveViewServer, AClosedStreamStopsAskingThePipelineForFrames) {
  LiveViewServer s(test_config(), 0.0);
  ASSERT_TRUE(s.start().is_ok());
  {
    StreamReader st(s.port());
    ASSERT_TRUE(st.open());
    ASSERT_TRUE(eventually([&] { return s.counters().streams_now == 1; }));
  }
  ASSERT_TRUE(eventually([&] { return s.counters().streams_now == 0; }));
  EXPECT_EQ(s.offer(kFrame, {}, 0), OfferResult::kNoClient);
  EXPECT_TRUE(eventually([&] { return s.counters().clients_now == 0; }));
}

TEST(LiveViewServer, APortInUseIsAClearStartUpError) {
  LiveViewServer a(test_config(), 0.0);
  ASSERT_TRUE(a.start().is_ok());
  LiveViewConfig c = test_config();
  c.port = a.port();
  LiveViewServer b(c, 0.0);
  const Status st = b.start();
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message.find("127.0.0.1:" + std::to_string(a.port())), std::string::npos)
      << st.message;
}

TEST(LiveViewServer, StopsWithOpenClientsAndRestartsNothing) {
  auto s = std::make_unique<LiveViewServer>(test_config(), 0.0);
  ASSERT_TRUE(s->start().is_ok());
  const int port = s->port();
  Producer* p = new Producer(*s, kFrame);
  StreamReader st(port);
  ASSERT_TRUE(st.open());
  ASSERT_TRUE(st.next_part("twinsightframe"));
  s->stop();
  s->stop();  // idempotent
  EXPECT_EQ(s->offer(kFrame, {}, 0), OfferResult::kNotRunning);
  delete p;
  s.reset();
  TcpClient after(port, 1.0);
  EXPECT_FALSE(after.connected());
}

}  // namespace
}  // namespace twinsight::liveview
