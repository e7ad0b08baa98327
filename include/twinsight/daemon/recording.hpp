// The daemon's recorder wiring (docs/recording.md): makes the record::Recorder
// of the `recording:` section, taps the heading receiver's datagrams into it
// and offers it the frames the pipeline thread processes. The recorder is
// thread-safe; these helpers run on the thread that calls them (start-up: the
// main thread; record_frame: the pipeline thread; recording_status: the Asio
// thread).
#pragma once
#include <memory>
#include <string>

#include "twinsight/core/frame.hpp"
#include "twinsight/daemon/app_config.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/record/recorder.hpp"

namespace twinsight::daemon {

/// Null when recording.enabled is false; otherwise a started recorder writing to
/// recording.dir/rec-YYYYMMDD-HHMMSS. Throws std::runtime_error naming the folder when it
/// cannot be created (a start-up failure).
std::unique_ptr<record::Recorder> start_recorder(const AppConfig& cfg);

/// Every datagram `receiver` gets is offered to `recorder` (before start()). The recorder
/// must outlive the receiver's network activity.
void tap_datagrams(net::HeadingReceiver& receiver, record::Recorder& recorder);

/// Offers one processed frame with the configured camera pose (pipeline thread).
void record_frame(record::Recorder& recorder, const Frame& frame, const AppConfig& cfg);

/// " rec=STATE frames=N drops=D MB=X" for the status line; "" when `recorder` is null.
std::string recording_status(const record::Recorder* recorder);

}  // namespace twinsight::daemon
