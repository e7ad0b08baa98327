#include "twinsight/pose/pose_packet.hpp"

#include <charconv>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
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

/// A float as its double value (printed as the shortest decimal that round-trips it);
/// non-finite as null.
nlohmann::ordered_json number(float v) {
  if (!std::isfinite(v)) return nullptr;
  return static_cast<double>(v);
}

void text_float(std::string& s, std::string_view k, float v) {
  s += ' ';
  s += k;
  s += '=';
  append_float(s, v);
}

nlohmann::ordered_json robot_json(const RobotPose& r) {
  nlohmann::ordered_json j;
  j["robot_id"] = r.robot_id;
  j["state"] = r.state;
  j["x_m"] = number(r.x_m);
  j["y_m"] = number(r.y_m);
  j["field_x_m"] = number(r.field_x_m);
  j["field_y_m"] = number(r.field_y_m);
  j["heading_rad"] = number(r.heading_rad);
  j["vx_m_s"] = number(r.vx_m_s);
  j["vy_m_s"] = number(r.vy_m_s);
  j["cov_xx_m2"] = number(r.cov_xx_m2);
  j["cov_xy_m2"] = number(r.cov_xy_m2);
  j["cov_yy_m2"] = number(r.cov_yy_m2);
  j["confidence"] = number(r.confidence);
  j["age_ms"] = r.age_ms;
  return j;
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
  nlohmann::ordered_json j;
  j["version"] = p.version;
  j["team_id"] = p.team_id;
  j["observer_id"] = p.observer_id;
  j["flags"] = p.flags;
  j["seq"] = p.seq;
  j["stamp_ns"] = p.stamp_ns;
  j["observer_field_x_m"] = number(p.observer_field_x_m);
  j["observer_field_y_m"] = number(p.observer_field_y_m);
  j["observer_field_heading_rad"] = number(p.observer_field_heading_rad);
  if (p.version == kWireVersion) {
    j["frame"] = frame_name(p.frame);
    j["inputs"] = p.inputs;
    nlohmann::ordered_json& status = j["input_status"] = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < std::size(kInputNames); ++i) {
      status[std::string(kInputNames[i])] = input_state_name(state_of(p, i));
    }
    j["static_camera"] = (p.inputs & kInputsStaticCamera) != 0;
    j["observer_cov_xx_m2"] = number(p.observer_cov_xx_m2);
    j["observer_cov_xy_m2"] = number(p.observer_cov_xy_m2);
    j["observer_cov_yy_m2"] = number(p.observer_cov_yy_m2);
    j["observer_cov_theta_rad2"] = number(p.observer_cov_theta_rad2);
  }
  nlohmann::ordered_json& robots = j["robots"] = nlohmann::ordered_json::array();
  for (const RobotPose& r : p.robots) robots.push_back(robot_json(r));
  return j.dump();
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
