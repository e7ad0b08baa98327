// The daemon's stage list. Lead: add the vision stages here, in order:
//   detector, heading, foot, ground projection, tracker, identifier,
// e.g. pipeline.add_stage(std::make_unique<DetectStage>(cfg.detector));
#include "twinsight/daemon/pipeline.hpp"

namespace twinsight::daemon {

void add_default_stages(Pipeline& /*pipeline*/, const AppConfig& /*cfg*/) {}

}  // namespace twinsight::daemon
