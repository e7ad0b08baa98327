#include "twinsight/daemon/live_view_stage.hpp"

namespace twinsight::daemon {
namespace {

class LiveViewStage final : public Stage {
 public:
  explicit LiveViewStage(liveview::LiveViewServer& server) : server_(server) {}
  [[nodiscard]] const char* name() const override { return "view"; }
  Status run(const Frame& frame, FrameResult& result) override {
    (void)server_.offer(frame.bgr, result.out, frame.seq);  // counted by the server
    return Status::ok();
  }

 private:
  liveview::LiveViewServer& server_;
};

}  // namespace

std::unique_ptr<Stage> make_live_view_stage(liveview::LiveViewServer& server) {
  return std::make_unique<LiveViewStage>(server);
}

}  // namespace twinsight::daemon
