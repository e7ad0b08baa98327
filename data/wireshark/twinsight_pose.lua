-- Wireshark dissector: twinsight's fused-pose packet, wire version 1
-- (docs/pose_packet.md, include/twinsight/pose/pose_wire.hpp). Fields under
-- "twinsight_pose.". The MAC is shown, not checked (that needs the team key).
-- Use: tshark -X lua_script:twinsight_pose.lua ... or copy to ~/.local/lib/wireshark/plugins/.
-- Decodes UDP port 17010 (the default) and, heuristically, any UDP datagram that
-- starts with "TWSP" and version 1.

local p = Proto("twinsight_pose", "twinsight fused-pose packet")

local HEADER = 44
local RECORD = 52
local MAC = 16
local MAX_ROBOTS = 16

local f = p.fields
f.magic = ProtoField.string("twinsight_pose.magic", "Magic")
f.version = ProtoField.uint8("twinsight_pose.version", "Version", base.DEC)
f.robot_count = ProtoField.uint8("twinsight_pose.robot_count", "Robot count", base.DEC)
f.team_id = ProtoField.uint16("twinsight_pose.team_id", "Team id", base.DEC)
f.observer_id = ProtoField.uint16("twinsight_pose.observer_id", "Observer id", base.DEC)
f.reserved = ProtoField.uint16("twinsight_pose.reserved", "Reserved", base.HEX)
f.flags = ProtoField.uint32("twinsight_pose.flags", "Flags", base.HEX)
f.flag_pose = ProtoField.bool("twinsight_pose.flags.observer_pose", "Observer pose known", 32, nil, 0x1)
f.flag_heading = ProtoField.bool("twinsight_pose.flags.observer_heading", "Observer heading known", 32, nil, 0x2)
f.seq = ProtoField.uint64("twinsight_pose.seq", "Sequence number", base.DEC)
f.stamp_ns = ProtoField.int64("twinsight_pose.stamp_ns", "Frame time (ns, observer CLOCK_MONOTONIC)", base.DEC)
f.obs_x = ProtoField.float("twinsight_pose.observer_field_x_m", "Observer field x (m)")
f.obs_y = ProtoField.float("twinsight_pose.observer_field_y_m", "Observer field y (m)")
f.obs_heading = ProtoField.float("twinsight_pose.observer_field_heading_rad", "Observer field heading (rad)")
f.robot = ProtoField.none("twinsight_pose.robot", "Robot")
f.robot_id = ProtoField.uint8("twinsight_pose.robot.id", "Robot id", base.DEC, { [255] = "unidentified" })
f.robot_reserved = ProtoField.uint8("twinsight_pose.robot.reserved", "Reserved", base.HEX)
f.state = ProtoField.uint16("twinsight_pose.robot.state", "State", base.HEX)
local state_bits = { "visible", "predicted", "heading_identified", "position_only", "fallen",
                     "field_position", "heading", "velocity" }
local state_fields = {}
for i, name in ipairs(state_bits) do
  state_fields[i] = ProtoField.bool("twinsight_pose.robot.state." .. name, name, 16, nil, 2 ^ (i - 1))
  f["state_" .. name] = state_fields[i]
end
local robot_floats = {
  { "x_m", "x, observer frame (m)" }, { "y_m", "y, observer frame (m)" },
  { "field_x_m", "x, field frame (m)" }, { "field_y_m", "y, field frame (m)" },
  { "heading_rad", "Heading, field frame (rad)" },
  { "vx_m_s", "vx, observer frame (m/s)" }, { "vy_m_s", "vy, observer frame (m/s)" },
  { "cov_xx_m2", "Covariance xx (m^2)" }, { "cov_xy_m2", "Covariance xy (m^2)" },
  { "cov_yy_m2", "Covariance yy (m^2)" }, { "confidence", "Identity confidence" },
}
local float_fields = {}
for i, d in ipairs(robot_floats) do
  float_fields[i] = ProtoField.float("twinsight_pose.robot." .. d[1], d[2])
  f["robot_" .. d[1]] = float_fields[i]
end
f.age_ms = ProtoField.uint32("twinsight_pose.robot.age_ms", "Age (ms)", base.DEC)
f.mac = ProtoField.bytes("twinsight_pose.mac", "MAC (HMAC-SHA256, first 16 bytes)")

local e_short = ProtoExpert.new("twinsight_pose.too_short", "Shorter than 60 bytes",
                                expert.group.MALFORMED, expert.severity.ERROR)
local e_count = ProtoExpert.new("twinsight_pose.too_many_robots", "More than 16 robots",
                                expert.group.MALFORMED, expert.severity.ERROR)
local e_length = ProtoExpert.new("twinsight_pose.bad_length", "Size does not match robot_count",
                                 expert.group.MALFORMED, expert.severity.ERROR)
p.experts = { e_short, e_count, e_length }

p.prefs.port = Pref.uint("UDP port", 17010, "UDP port of the pose multicast")

local function looks_like_pose(tvb)
  return tvb:captured_len() >= 5 and tvb(0, 4):string() == "TWSP" and tvb(4, 1):uint() == 1
end

function p.dissector(tvb, pinfo, tree)
  local len = tvb:captured_len()
  if len < 6 then return 0 end
  pinfo.cols.protocol = "TWSP"
  local t = tree:add(p, tvb(), "twinsight fused-pose packet")
  t:add(f.magic, tvb(0, 4))
  t:add(f.version, tvb(4, 1))
  local count = tvb(5, 1):uint()
  local ct = t:add(f.robot_count, tvb(5, 1))
  if len < HEADER + MAC then
    t:add_proto_expert_info(e_short)
    return len
  end
  if count > MAX_ROBOTS then
    ct:add_proto_expert_info(e_count)
    return len
  end
  if len ~= HEADER + MAC + RECORD * count then
    t:add_proto_expert_info(e_length)
    return len
  end
  t:add_le(f.team_id, tvb(6, 2))
  t:add_le(f.observer_id, tvb(8, 2))
  t:add_le(f.reserved, tvb(10, 2))
  local ft = t:add_le(f.flags, tvb(12, 4))
  ft:add_le(f.flag_pose, tvb(12, 4))
  ft:add_le(f.flag_heading, tvb(12, 4))
  t:add_le(f.seq, tvb(16, 8))
  t:add_le(f.stamp_ns, tvb(24, 8))
  t:add_le(f.obs_x, tvb(32, 4))
  t:add_le(f.obs_y, tvb(36, 4))
  t:add_le(f.obs_heading, tvb(40, 4))
  for r = 0, count - 1 do
    local off = HEADER + RECORD * r
    local id = tvb(off, 1):uint()
    local rt = t:add(f.robot, tvb(off, RECORD))
    rt:set_text(id == 255 and "Robot (unidentified)" or string.format("Robot %d", id))
    rt:add(f.robot_id, tvb(off, 1))
    rt:add(f.robot_reserved, tvb(off + 1, 1))
    local st = rt:add_le(f.state, tvb(off + 2, 2))
    for _, sf in ipairs(state_fields) do st:add_le(sf, tvb(off + 2, 2)) end
    for i, ff in ipairs(float_fields) do rt:add_le(ff, tvb(off + 4 * i, 4)) end
    rt:add_le(f.age_ms, tvb(off + 48, 4))
  end
  t:add(f.mac, tvb(len - MAC, MAC))
  pinfo.cols.info = string.format("team %d observer %d seq %s, %d robots", tvb(6, 2):le_uint(),
                                  tvb(8, 2):le_uint(), tostring(tvb(16, 8):le_uint64()), count)
  return len
end

local function heuristic(tvb, pinfo, tree)
  if not looks_like_pose(tvb) then return false end
  p.dissector(tvb, pinfo, tree)
  return true
end
p:register_heuristic("udp", heuristic)

local registered = nil
local function register_port()
  local udp = DissectorTable.get("udp.port")
  if registered then udp:remove(registered, p) end
  udp:add(p.prefs.port, p)
  registered = p.prefs.port
end
function p.prefs_changed() register_port() end
register_port()
