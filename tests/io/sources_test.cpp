#include "twinsight/io/sources.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "twinsight/io/source_config.hpp"

namespace twinsight::io {
namespace {
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("twinsight_io_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

cv::Mat pattern(int i) {
  cv::Mat m(48, 64, CV_8UC3, cv::Scalar(10.0 * i, 100, 200));
  return m;
}

/// GStreamer's own threads live in uninstrumented libraries (GLib, GObject,
/// plug-ins) that TSan reports on wholesale; our source code around them is
/// single-threaded here. The daemon black-box tests cover GStreamer end to end.
#if defined(__SANITIZE_THREAD__)
#define TWINSIGHT_SKIP_GST_UNDER_TSAN() GTEST_SKIP() << "GStreamer internals under TSan"
#else
#define TWINSIGHT_SKIP_GST_UNDER_TSAN() (void)0
#endif

SourceConfig parse(const std::string& yaml) {
  return parse_source_config(config::Map::load_string(yaml, "test.yaml"));
}

TEST(ImageFolderSource, ReadsSortedImagesAndSkipsBadOnes) {
  const fs::path dir = temp_dir("folder");
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(cv::imwrite((dir / ("img_" + std::to_string(i) + ".png")).string(), pattern(i)));
  }
  std::ofstream(dir / "img_2b.png") << "not a png";  // sorts between 2 and 3
  std::ofstream(dir / "notes.txt") << "ignored";
  ImageFolderSource src(dir.string(), 0.0);
  ASSERT_TRUE(src.open().is_ok());
  EXPECT_EQ(src.image_count(), 6U);
  Frame f;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(src.read(f).is_ok()) << i;
    EXPECT_EQ(f.seq, static_cast<std::uint64_t>(i));
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    EXPECT_EQ(f.bgr.at<cv::Vec3b>(0, 0)[0], 10 * i);
    EXPECT_GT(f.stamp_ns, 0);
  }
  EXPECT_EQ(src.read(f).code, StatusCode::kEndOfStream);
  EXPECT_EQ(src.skipped(), 1U);
  fs::remove_all(dir);
}

TEST(ImageFolderSource, MissingOrEmptyFolderIsNotFound) {
  ImageFolderSource missing("/nonexistent/twinsight", 0.0);
  const Status s = missing.open();
  EXPECT_EQ(s.code, StatusCode::kNotFound);
  EXPECT_NE(s.message.find("/nonexistent/twinsight"), std::string::npos);
  const fs::path dir = temp_dir("empty");
  ImageFolderSource empty(dir.string(), 0.0);
  EXPECT_EQ(empty.open().code, StatusCode::kNotFound);
  fs::remove_all(dir);
}

TEST(VideoFileSource, ReadsAVideoWrittenByTheTest) {
  const fs::path dir = temp_dir("video");
  const std::string path = (dir / "clip.avi").string();
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 12; ++i) w.write(pattern(i));
  }
  VideoFileSource src(path, 0.0);
  ASSERT_TRUE(src.open().is_ok());
  Frame f;
  int n = 0;
  Status s;
  while ((s = src.read(f)).is_ok()) {
    EXPECT_EQ(f.seq, static_cast<std::uint64_t>(n));
    EXPECT_EQ(f.bgr.size(), cv::Size(64, 48));
    ++n;
  }
  EXPECT_EQ(s.code, StatusCode::kEndOfStream);
  EXPECT_EQ(n, 12);
  fs::remove_all(dir);
}

TEST(VideoFileSource, UnreadableVideoFailsToOpen) {
  const fs::path dir = temp_dir("badvideo");
  std::ofstream(dir / "junk.avi") << "this is not a video";
  VideoFileSource junk((dir / "junk.avi").string(), 0.0);
  EXPECT_FALSE(junk.open().is_ok());
  VideoFileSource missing((dir / "missing.avi").string(), 0.0);
  EXPECT_EQ(missing.open().code, StatusCode::kNotFound);
  fs::remove_all(dir);
}

TEST(GstreamerSource, VideoTestSrc) {
  TWINSIGHT_SKIP_GST_UNDER_TSAN();
  GstreamerSource src(
      "videotestsrc num-buffers=7 ! video/x-raw,width=160,height=120 ! videoconvert ! appsink");
  ASSERT_TRUE(src.open().is_ok());
  Frame f;
  int n = 0;
  while (src.read(f).is_ok()) {
    EXPECT_EQ(f.bgr.size(), cv::Size(160, 120));
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    ++n;
  }
  EXPECT_EQ(n, 7);
}

TEST(GstreamerSource, BrokenPipelineFailsToOpen) {
  TWINSIGHT_SKIP_GST_UNDER_TSAN();
  GstreamerSource src("nosuchelement_twinsight ! appsink");
  EXPECT_FALSE(src.open().is_ok());
}

TEST(V4l2Source, MissingDeviceIsNotFound) {
  SourceConfig c = parse("uri: v4l2:/dev/video99\n");
  V4l2Source src(c);
  const Status s = src.open();
  EXPECT_EQ(s.code, StatusCode::kNotFound);
  EXPECT_NE(s.message.find("/dev/video99"), std::string::npos) << s.message;
}

TEST(V4l2Source, NonDeviceIsAnError) {
  SourceConfig c = parse("uri: v4l2:/dev/null\n");
  V4l2Source src(c);
  const Status s = src.open();
  EXPECT_FALSE(s.is_ok());
  EXPECT_NE(s.message.find("/dev/null"), std::string::npos) << s.message;
}

TEST(V4l2Stamp, MonotonicPassesThroughRealtimeIsShifted) {
  EXPECT_EQ(v4l2_stamp_to_monotonic(5, 250, true, 0, 0), 5'000'250'000LL);
  // Wall clock 1000 s while monotonic is 10 s: a wall stamp of 999.5 s is mono 9.5 s.
  EXPECT_EQ(v4l2_stamp_to_monotonic(999, 500000, false, 10'000'000'000LL, 1000'000'000'000LL),
            9'500'000'000LL);
}

TEST(SourceConfig, DefaultsAndSchemes) {
  SourceConfig d = parse("{}");
  EXPECT_EQ(d.kind, SourceKind::kSim);  // as shipped: the synthetic demo
  EXPECT_EQ(d.target, "crossing");
  EXPECT_EQ(d.width_px, 1280);
  EXPECT_EQ(d.height_px, 720);
  EXPECT_EQ(d.fps_hz, 30);
  EXPECT_FALSE(d.controls.exposure_auto);
  EXPECT_FALSE(d.controls.white_balance_auto);
  EXPECT_EQ(parse("uri: file:/a/b.avi").kind, SourceKind::kFile);
  EXPECT_EQ(parse("uri: folder:/a").target, "/a");
  EXPECT_EQ(parse("uri: 'gst:videotestsrc ! appsink'").kind, SourceKind::kGstreamer);
  SourceConfig m = parse("uri: v4l2:/dev/video2\npixel_format: mjpeg\non_end: stop\n"
                         "controls: {exposure_100us: 300, gain: 4, white_balance_temperature_k: 5000}\n");
  EXPECT_EQ(m.kind, SourceKind::kV4l2);
  EXPECT_EQ(m.target, "/dev/video2");
  EXPECT_EQ(m.pixel_format, PixelFormat::kMjpeg);
  EXPECT_EQ(m.on_end, EndAction::kStop);
  EXPECT_EQ(m.controls.exposure_100us, 300);
  EXPECT_EQ(m.controls.white_balance_temperature_k, 5000);
}

TEST(SourceConfig, RejectsBadValuesNamingTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"uri: http://x", "source.uri"},
      {"uri: 'gst:videotestsrc'", "source.uri"},
      {"width_px: 0", "source.width_px"},
      {"pixel_format: rgb", "source.pixel_format"},
      {"controls: {gain: -5}", "source.controls.gain"},
      {"controls: {shutter: 1}", "source.controls.shutter"},
      {"reopen_initial_ms: 500\nreopen_max_ms: 100", "source.reopen_max_ms"},
      {"colour: red", "source.colour"},
  };
  for (const auto& [yaml, key] : cases) {
    config::Map m(YAML::Load(yaml), "t.yaml", "source");
    try {
      (void)parse_source_config(m);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(MakeSource, SimRendersTheSyntheticWorld) {
  // An unknown scenario fails at open with its name.
  MadeSource bad = make_source(parse("uri: sim:no_such_scenario"));
  ASSERT_NE(bad.source, nullptr);
  const Status st = bad.source->open();
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message.find("no_such_scenario"), std::string::npos) << st.message;

  MadeSource s = make_source(parse(
      "uri: sim:crossing\nwidth_px: 320\nheight_px: 180\n"
      "sim: {heading_address: '', paced: false, first_source_port: 0}"));
  ASSERT_NE(s.source, nullptr);
  EXPECT_EQ(s.source->describe(), "sim:crossing");
  ASSERT_TRUE(s.source->open().is_ok());
  Frame a, b;
  ASSERT_TRUE(s.source->read(a).is_ok());
  ASSERT_TRUE(s.source->read(b).is_ok());
  EXPECT_EQ(a.bgr.cols, 320);
  EXPECT_EQ(a.bgr.rows, 180);
  EXPECT_GT(b.stamp_ns, a.stamp_ns);
  EXPECT_EQ(b.seq, a.seq + 1);
  s.source->close();

  MadeSource f = make_source(parse("uri: folder:/tmp"));
  ASSERT_NE(f.source, nullptr);
  EXPECT_EQ(f.source->describe(), "folder:/tmp");
}

}  // namespace
}  // namespace twinsight::io
