#include "twinsight/view/scene.hpp"

namespace twinsight::view {

void fill_scene(const pipeline::FrameOutput& out, std::uint64_t seq, Scene& scene) {
  scene.seq = seq;
  scene.stamp_ns = out.stamp_ns;
  scene.observations.assign(out.observations.begin(), out.observations.end());
  scene.robots.assign(out.robots.begin(), out.robots.end());
  scene.tracklets.clear();
  for (const track::Tracklet& t : out.tracklets) {
    TrackletMark m;
    m.id = t.id;
    m.state = t.state;
    m.box = t.box;
    if (!t.history.empty() && t.history.front().detected) {
      m.detected = true;
      m.obs = t.history.front().obs;
    }
    scene.tracklets.push_back(m);
  }
}

}  // namespace twinsight::view
