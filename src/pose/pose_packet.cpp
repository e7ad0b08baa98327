#include "twinsight/pose/pose_packet.hpp"

#include <charconv>
#include <iterator>
#include <cmath>
#include <string_view>

namespace twinsight::pose {
namespace {

constexpr std::string_view kStateNames[] = {
    "visible",        "predicted", "heading_identified", "position_only", "fallen",
    "field_position", "heading",   "velocity",
};
constexpr std::string_view kPacketFlagNames[] = {"observer_pose", "observer_heading"};

template <std::size_t N>
std::string bit_names(std::uint64_t bits, const std::string_view (&names)[N], int width) {
  if (bits == 0) return "none";
  std::string s;
  for (int i = 0; i < width; ++i) {
    if (((bits >> i) & 1U) == 0) continue;
    if (!s.empty()) s += '|';
    if (static_cast<std::size_t>(i) < N) {
      s += names[i];
    } else {
      s += "bit" + std::to_string(i);
    }
  }
  return s;
}

void append_float(std::string& s, float v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(v));
  s.append(buf, r.ptr);
}

void key(std::string& s, std::string_view k) {
  if (s.back() != '{') s += ',';
  s += '"';
  s += k;
  s += "\":";
}

template <typename T>
void field_int(std::string& s, std::string_view k, T v) {
  key(s, k);
  s += std::to_string(v);
}

void field_float(std::string& s, std::string_view k, float v) {
  key(s, k);
  append_float(s, v);
}

void text_float(std::string& s, std::string_view k, float v) {
  s += ' ';
  s += k;
  s += '=';
  append_float(s, v);
}

constexpr std::string_view kInputNames[] = {"heading", "head_joints", "trunk", "field_pose"};
constexpr std::string_view kInputStateNames[] = {"not_used", "missing", "stale", "fresh"};

InputState state_of(const PosePacket& p, std::size_t i) {
  return input_state(p.inputs, static_cast<ObserverInputBit>(i));
}

}  // namespace

std::string frame_name(PoseFrame f) {
  switch (f) {
    case PoseFrame::kEgocentric: return "egocentric";
    case PoseFrame::kField: return "field";
  }
  return "frame" + std::to_string(static_cast<unsigned>(f));
}

std::string input_state_name(InputState s) {
  return std::string(kInputStateNames[static_cast<std::size_t>(s) & 3U]);
}

std::string robot_state_names(std::uint16_t state) { return bit_names(state, kStateNames, 16); }

std::string packet_flag_names(std::uint32_t flags) {
  return bit_names(flags, kPacketFlagNames, 32);
}

std::string to_json(const PosePacket& p) {
  std::string s = "{";
  field_int(s, "version", unsigned{p.version});
  field_int(s, "team_id", unsigned{p.team_id});
  field_int(s, "observer_id", unsigned{p.observer_id});
  field_int(s, "flags", p.flags);
  field_int(s, "seq", p.seq);
  field_int(s, "stamp_ns", p.stamp_ns);
  field_float(s, "observer_field_x_m", p.observer_field_x_m);
  field_float(s, "observer_field_y_m", p.observer_field_y_m);
  field_float(s, "observer_field_heading_rad", p.observer_field_heading_rad);
  if (p.version == kWireVersion) {
    key(s, "frame");
    s += '"';
    s += frame_name(p.frame);
    s += '"';
    field_int(s, "inputs", unsigned{p.inputs});
    key(s, "input_status");
    s += '{';
    for (std::size_t i = 0; i < std::size(kInputNames); ++i) {
      key(s, kInputNames[i]);
      s += '"';
      s += input_state_name(state_of(p, i));
      s += '"';
    }
    s += '}';
    key(s, "static_camera");
    s += (p.inputs & kInputsStaticCamera) != 0 ? "true" : "false";
    field_float(s, "observer_cov_xx_m2", p.observer_cov_xx_m2);
    field_float(s, "observer_cov_xy_m2", p.observer_cov_xy_m2);
    field_float(s, "observer_cov_yy_m2", p.observer_cov_yy_m2);
    field_float(s, "observer_cov_theta_rad2", p.observer_cov_theta_rad2);
  }
  key(s, "robots");
  s += '[';
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const RobotPose& r = p.robots[i];
    if (i > 0) s += ',';
    s += '{';
    field_int(s, "robot_id", unsigned{r.robot_id});
    field_int(s, "state", unsigned{r.state});
    field_float(s, "x_m", r.x_m);
    field_float(s, "y_m", r.y_m);
    field_float(s, "field_x_m", r.field_x_m);
    field_float(s, "field_y_m", r.field_y_m);
    field_float(s, "heading_rad", r.heading_rad);
    field_float(s, "vx_m_s", r.vx_m_s);
    field_float(s, "vy_m_s", r.vy_m_s);
    field_float(s, "cov_xx_m2", r.cov_xx_m2);
    field_float(s, "cov_xy_m2", r.cov_xy_m2);
    field_float(s, "cov_yy_m2", r.cov_yy_m2);
    field_float(s, "confidence", r.confidence);
    field_int(s, "age_ms", r.age_ms);
    s += '}';
  }
  s += "]}";
  return s;
}

std::string to_text(const PosePacket& p) {
  std::string head = "team=" + std::to_string(p.team_id) +
                     " observer=" + std::to_string(p.observer_id) +
                     " seq=" + std::to_string(p.seq) + " stamp_ns=" + std::to_string(p.stamp_ns);
  if ((p.flags & (kObserverPoseKnown | kObserverHeadingKnown)) != 0) {
    text_float(head, "obs_x_m", p.observer_field_x_m);
    text_float(head, "obs_y_m", p.observer_field_y_m);
    text_float(head, "obs_heading_rad", p.observer_field_heading_rad);
  }
  if (p.version == kWireVersion) {
    head += " frame=";
    head += frame_name(p.frame);
    head += " inputs=";
    for (std::size_t i = 0; i < std::size(kInputNames); ++i) {
      if (i > 0) head += ',';
      head += kInputNames[i];
      head += ':';
      head += input_state_name(state_of(p, i));
    }
    head += (p.inputs & kInputsStaticCamera) != 0 ? " camera=static" : " camera=chain";
  }
  if (p.robots.empty()) return head + " robots=0\n";
  std::string s;
  for (const RobotPose& r : p.robots) {
    s += head;
    s += " robot=";
    s +=
        r.robot_id == kUnidentifiedRobot ? std::string("unidentified") : std::to_string(r.robot_id);
    s += " state=" + robot_state_names(r.state);
    text_float(s, "x_m", r.x_m);
    text_float(s, "y_m", r.y_m);
    if ((r.state & kFieldPositionValid) != 0) {
      text_float(s, "field_x_m", r.field_x_m);
      text_float(s, "field_y_m", r.field_y_m);
    }
    text_float(s, "heading_rad", r.heading_rad);
    text_float(s, "vx_m_s", r.vx_m_s);
    text_float(s, "vy_m_s", r.vy_m_s);
    text_float(s, "cov_xx_m2", r.cov_xx_m2);
    text_float(s, "cov_xy_m2", r.cov_xy_m2);
    text_float(s, "cov_yy_m2", r.cov_yy_m2);
    text_float(s, "confidence", r.confidence);
    s += " age_ms=" + std::to_string(r.age_ms) + "\n";
  }
  return s;
}

}  // namespace twinsight::pose
