// The pipeline's last stage when the live view is on: hands the frame and its
// results to the live view server (liveview::LiveViewServer::offer), which
// copies them only when a client is watching and max_fps allows, and never
// waits for a client. Its time per frame shows as "view=" in the status line.
// Runs on the pipeline thread; the server must outlive the pipeline.
#pragma once
#include <memory>

#include "twinsight/daemon/pipeline.hpp"
#include "twinsight/liveview/server.hpp"

namespace twinsight::daemon {

std::unique_ptr<Stage> make_live_view_stage(liveview::LiveViewServer& server);

}  // namespace twinsight::daemon
