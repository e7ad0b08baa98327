-- Wireshark dissector: twinsight's fused-pose packet, wire versions 2 and 1
-- (docs/pose_packet.md, include/twinsight/pose/pose_wire.hpp). Fields under
-- "twinsight_pose.". The MAC is shown, not checked (that needs the team key).
-- Use: tshark -X lua_script:twinsight_pose.lua ... or copy to ~/.local/lib/wireshark/plugins/.
-- Decodes UDP port 17010 (the default) and, heuristically, any UDP datagram that
-- starts with "TWSP" and version 1 or 2.

local p = Proto("twinsight_pose", "twinsight fused-pose packet")

local HEADER_V1 = 44
local HEADER_V2 = 64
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
f.frame = ProtoField.uint8("twinsight_pose.frame", "Frame", base.DEC, { [0] = "egocentric", [1] = "field" })
f.reserved2 = ProtoField.uint8("twinsight_pose.reserved2", "Reserved", base.HEX)
f.inputs = ProtoField.uint16("twinsight_pose.inputs", "Observer inputs", base.HEX)
local input_states = { [0] = "not_used", [1] = "missing", [2] = "stale", [3] = "fresh" }
local input_names = { "heading", "head_joints", "trunk", "field_pose" }
local input_fields = {}
for i, name in ipairs(input_names) do
  input_fields[i] = ProtoField.uint16("twinsight_pose.inputs." .. name, name, base.DEC, input_states,
                                      3 * 4 ^ (i - 1))
  f["input_" .. name] = input_fields[i]
end
f.static_camera = ProtoField.bool("twinsight_pose.inputs.static_camera", "static_camera", 16, nil, 0x100)
f.obs_cov_xx = ProtoField.float("twinsight_pose.observer_cov_xx_m2", "Observer covariance xx (m^2)")
f.obs_cov_xy = ProtoField.float("twinsight_pose.observer_cov_xy_m2", "Observer covariance xy (m^2)")
f.obs_cov_yy = ProtoField.float("twinsight_pose.observer_cov_yy_m2", "Observer covariance yy (m^2)")
f.obs_cov_theta = ProtoField.float("twinsight_pose.observer_cov_theta_rad2", "Observer heading variance (rad^2)")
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

-- A malformed-packet error "twinsight_pose.<name>".
local function malformed(name, text)
  return ProtoExpert.new("twinsight_pose." .. name, text, expert.group.MALFORMED,
                         expert.severity.ERROR)
end
local e_short = malformed("too_short", "Shorter than 60 bytes (80 for version 2)")
local e_count = malformed("too_many_robots", "More than 16 robots")
local e_version = malformed("bad_version", "Unknown wire version")
local e_length = malformed("bad_length", "Size does not match robot_count")
p.experts = { e_short, e_count, e_version, e_length }

p.prefs.port = Pref.uint("UDP port", 17010, "UDP port of the pose multicast")

local function looks_like_pose(tvb)
  if tvb:captured_len() < 5 or tvb(0, 4):string() ~= "TWSP" then return false end
  local v = tvb(4, 1):uint()
  return v == 1 or v == 2
end

function p.dissector(tvb, pinfo, tree)
  local len = tvb:captured_len()
  if len < 6 then return 0 end
  pinfo.cols.protocol = "TWSP"
  local t = tree:add(p, tvb(), "twinsight fused-pose packet")
  t:add(f.magic, tvb(0, 4))
  local vt = t:add(f.version, tvb(4, 1))
  local version = tvb(4, 1):uint()
  local count = tvb(5, 1):uint()
  local ct = t:add(f.robot_count, tvb(5, 1))
  if version ~= 1 and version ~= 2 then
    vt:add_proto_expert_info(e_version)
    return len
  end
  local HEADER = version == 2 and HEADER_V2 or HEADER_V1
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
  if version == 2 then
    t:add(f.frame, tvb(44, 1))
    t:add(f.reserved2, tvb(45, 1))
    local it = t:add_le(f.inputs, tvb(46, 2))
    for _, inf in ipairs(input_fields) do it:add_le(inf, tvb(46, 2)) end
    it:add_le(f.static_camera, tvb(46, 2))
    t:add_le(f.obs_cov_xx, tvb(48, 4))
    t:add_le(f.obs_cov_xy, tvb(52, 4))
    t:add_le(f.obs_cov_yy, tvb(56, 4))
    t:add_le(f.obs_cov_theta, tvb(60, 4))
  end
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
