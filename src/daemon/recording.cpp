#include "twinsight/daemon/recording.hpp"

#include <cstdio>

#include <spdlog/spdlog.h>

namespace twinsight::daemon {

std::unique_ptr<record::Recorder> start_recorder(const AppConfig& cfg) {
  if (!cfg.recording.enabled) return nullptr;
  record::RecordingInfo info;
  info.source = cfg.source.uri;
  info.config_file = cfg.file;
  info.calibration_file = cfg.camera.calibration_file;
  info.robot_ids = cfg.identifier.robot_ids;
  const std::string folder = record::recording_folder_name(cfg.recording.dir, realtime_now());
  auto rec = std::make_unique<record::Recorder>(cfg.recording, folder, info);
  rec->start();
  spdlog::info("recording to {} (at most {} MB, every {} frame(s))", folder,
               cfg.recording.max_size_mb, cfg.recording.every_nth_frame);
  return rec;
}

void tap_datagrams(net::HeadingReceiver& receiver, record::Recorder& recorder) {
  receiver.set_datagram_tap([&recorder](std::span<const std::uint8_t> bytes, TimeNs recv_ns,
                                        const boost::asio::ip::udp::endpoint& from, int robot_id) {
    (void)recorder.offer_datagram(bytes, recv_ns, from.address().to_string(), from.port(),
                                  robot_id);
  });
}

void record_frame(record::Recorder& recorder, const Frame& frame, const AppConfig& cfg) {
  record::FramePose pose;
  pose.observer_heading_rad = cfg.camera.observer_heading_rad;
  pose.cam_height_m = cfg.camera.height_m;
  pose.cam_pitch_rad = cfg.camera.pitch_rad;
  pose.cam_roll_rad = cfg.camera.roll_rad;
  (void)recorder.offer_frame(frame, pose);
}

std::string recording_status(const record::Recorder* recorder) {
  if (recorder == nullptr) return {};
  const record::RecorderCounters c = recorder->counters();
  char buf[160];
  std::snprintf(buf, sizeof buf, " rec=%s frames=%llu drops=%llu MB=%.1f",
                record::to_string(recorder->state()),
                static_cast<unsigned long long>(c.frames_written),
                static_cast<unsigned long long>(c.frames_dropped + c.datagrams_dropped),
                static_cast<double>(c.bytes_written) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace twinsight::daemon
