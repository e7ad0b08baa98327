// Fused-pose packet as the project uses it: the plain data (PosePacket, RobotPose, flag bits,
// DecodeResult) lives in the drop-in wire header pose_wire.hpp, which this header includes so
// that the daemon and the team's decoders share one definition. Added here: human-readable and
// JSON renderings, used by `twinsight listen` and matched by scripts/pose_listen.py.
// Pure functions; thread-compatible.
#pragma once
#include <cstdint>
#include <string>

#include "twinsight/pose/pose_wire.hpp"

namespace twinsight::pose {

/// "visible|heading_identified|..." for RobotPose::state bits ("none" for 0; unknown bits as
/// "bit<N>").
std::string robot_state_names(std::uint16_t state);
/// "observer_pose|observer_heading" for PosePacket::flags bits ("none" for 0).
std::string packet_flag_names(std::uint32_t flags);

/// "egocentric" | "field" ("frame<N>" for a value this version does not know).
std::string frame_name(PoseFrame f);
/// "not_used" | "missing" | "stale" | "fresh".
std::string input_state_name(InputState s);

/// One JSON object on one line (no trailing newline), written with nlohmann::ordered_json.
/// Keys in wire order, integers exact, floats as the shortest decimal that round-trips their
/// double value with a ".0" on whole numbers (as Python's repr), non-finite floats as null.
/// The same schema as `scripts/pose_listen.py --json`.
std::string to_json(const PosePacket& p);

/// Text rendering: one line per robot (a packet without robots gives one line), '\n'-terminated:
///   "team=1 observer=2 seq=7 stamp_ns=... robot=3 state=visible|... x_m=1.5 y_m=-0.25 ..."
std::string to_text(const PosePacket& p);

}  // namespace twinsight::pose
