-- Wireshark dissector: NimbRo topic transport v1 (UDP, non-FEC), as AIS-Bonn's
-- nimbro_network udp_sender sends it and twinsight's heading receiver reads it
-- (docs/nimbro.md). Fields under "nimbro_tt.". RobotHeading messages
-- (/robotmodel/robot_heading) are decoded when they travel uncompressed in one
-- datagram; a bz2 payload is shown as bytes.
-- Use: tshark -X lua_script:nimbro_tt.lua ... or copy to ~/.local/lib/wireshark/plugins/.
-- Decodes UDP ports 17001 (twinsight's default) and 5050 (the sender's default);
-- Decode As... or the "ports" preference adds others.

local p = Proto("nimbro_tt", "NimbRo topic transport v1")

local FIRST_HEADER = 154
local DATA_HEADER = 4
local MAX_DATAGRAM = 1444
local FIRST_PAYLOAD = 1290  -- payload bytes in the first packet
local DATA_PAYLOAD = 1440   -- payload bytes in each full data packet
local HEADING_TYPE = "robotcontrol/RobotHeading"

local f = p.fields
f.frag_id = ProtoField.uint16("nimbro_tt.frag_id", "Fragment id", base.DEC)
f.msg_id = ProtoField.uint16("nimbro_tt.msg_id", "Message id", base.DEC)
f.kind = ProtoField.string("nimbro_tt.kind", "Packet kind")
f.topic_name = ProtoField.string("nimbro_tt.topic_name", "Topic name")
f.topic_type = ProtoField.string("nimbro_tt.topic_type", "Topic type")
f.topic_md5 = ProtoField.string("nimbro_tt.topic_md5", "Topic type MD5")
f.remaining = ProtoField.uint16("nimbro_tt.remaining_packets", "Remaining packets", base.DEC)
f.flags = ProtoField.uint16("nimbro_tt.flags", "Flags", base.HEX)
f.flag_bz2 = ProtoField.bool("nimbro_tt.flags.compressed", "bz2 compressed", 16, nil, 0x0001)
f.flag_relay = ProtoField.bool("nimbro_tt.flags.relay", "Relay mode", 16, nil, 0x0002)
f.counter = ProtoField.uint16("nimbro_tt.topic_msg_counter", "Topic message counter", base.DEC)
f.payload_offset = ProtoField.uint32("nimbro_tt.payload_offset", "Payload offset in the message", base.DEC)
f.payload_length = ProtoField.uint32("nimbro_tt.payload_length", "Payload length", base.DEC)
f.payload = ProtoField.bytes("nimbro_tt.payload", "Payload")
f.rh_sec = ProtoField.uint32("nimbro_tt.robot_heading.stamp_sec", "stamp.sec", base.DEC)
f.rh_nsec = ProtoField.uint32("nimbro_tt.robot_heading.stamp_nsec", "stamp.nsec", base.DEC)
f.rh_heading = ProtoField.float("nimbro_tt.robot_heading.heading", "heading (rad)")
f.rh_qx = ProtoField.double("nimbro_tt.robot_heading.orientation_x", "orientationPR.x")
f.rh_qy = ProtoField.double("nimbro_tt.robot_heading.orientation_y", "orientationPR.y")
f.rh_qz = ProtoField.double("nimbro_tt.robot_heading.orientation_z", "orientationPR.z")
f.rh_qw = ProtoField.double("nimbro_tt.robot_heading.orientation_w", "orientationPR.w")
f.rh_fyaw = ProtoField.float("nimbro_tt.robot_heading.fyaw", "FYawPR (rad)")

local e_short = ProtoExpert.new("nimbro_tt.too_short", "Shorter than its header",
                                expert.group.MALFORMED, expert.severity.ERROR)
local e_long = ProtoExpert.new("nimbro_tt.too_long", "Longer than 1444 bytes",
                               expert.group.MALFORMED, expert.severity.ERROR)
local e_name = ProtoExpert.new("nimbro_tt.bad_name", "Name not NUL-terminated within 64 bytes",
                               expert.group.MALFORMED, expert.severity.ERROR)
local e_size = ProtoExpert.new("nimbro_tt.bad_heading_size", "RobotHeading is not 48 bytes",
                               expert.group.MALFORMED, expert.severity.WARN)
p.experts = { e_short, e_long, e_name, e_size }

p.prefs.ports = Pref.range("UDP ports", "17001,5050", "UDP ports of heading datagrams", 65535)

-- A NUL-padded name field: the text before the first NUL, and whether it had one.
local function padded_name(tvb, offset)
  local raw = tvb:raw(offset, 64)
  local nul = raw:find("\0", 1, true)
  if not nul then return raw, false end
  return raw:sub(1, nul - 1), true
end

local function add_robot_heading(tree, tvb, off)
  local t = tree:add(p, tvb(off, 48), "RobotHeading")
  t:add_le(f.rh_sec, tvb(off, 4))
  t:add_le(f.rh_nsec, tvb(off + 4, 4))
  t:add_le(f.rh_heading, tvb(off + 8, 4))
  t:add_le(f.rh_qx, tvb(off + 12, 8))
  t:add_le(f.rh_qy, tvb(off + 20, 8))
  t:add_le(f.rh_qz, tvb(off + 28, 8))
  t:add_le(f.rh_qw, tvb(off + 36, 8))
  t:add_le(f.rh_fyaw, tvb(off + 44, 4))
end

function p.dissector(tvb, pinfo, tree)
  local len = tvb:captured_len()
  if len < DATA_HEADER then return 0 end
  pinfo.cols.protocol = "NimbRo-TT"
  local t = tree:add(p, tvb(), "NimbRo topic transport v1")
  if len > MAX_DATAGRAM then t:add_proto_expert_info(e_long) end
  local frag = tvb(0, 2):le_uint()
  t:add_le(f.frag_id, tvb(0, 2))
  t:add_le(f.msg_id, tvb(2, 2))
  if frag ~= 0 then
    t:add(f.kind, "data")
    local plen = len - DATA_HEADER
    t:add(f.payload_offset, FIRST_PAYLOAD + (frag - 1) * DATA_PAYLOAD)
    t:add(f.payload_length, plen)
    if plen > 0 then t:add(f.payload, tvb(DATA_HEADER, plen)) else t:add_proto_expert_info(e_short) end
    pinfo.cols.info = string.format("data msg %d frag %d, %d bytes", tvb(2, 2):le_uint(), frag, plen)
    return len
  end
  t:add(f.kind, "first")
  if len < FIRST_HEADER then
    t:add_proto_expert_info(e_short)
    return len
  end
  local name, name_ok = padded_name(tvb, 4)
  local ti = t:add(f.topic_name, tvb(4, 64), name)
  if not name_ok then ti:add_proto_expert_info(e_name) end
  local ttype, type_ok = padded_name(tvb, 68)
  ti = t:add(f.topic_type, tvb(68, 64), ttype)
  if not type_ok then ti:add_proto_expert_info(e_name) end
  local md5 = ""
  for i = 0, 3 do md5 = md5 .. string.format("%08x", tvb(132 + 4 * i, 4):le_uint()) end
  t:add(f.topic_md5, tvb(132, 16), md5)
  t:add_le(f.remaining, tvb(148, 2))
  local ft = t:add_le(f.flags, tvb(150, 2))
  ft:add_le(f.flag_bz2, tvb(150, 2))
  ft:add_le(f.flag_relay, tvb(150, 2))
  t:add_le(f.counter, tvb(152, 2))
  local flags = tvb(150, 2):le_uint()
  local plen = len - FIRST_HEADER
  t:add(f.payload_offset, 0)
  t:add(f.payload_length, plen)
  if plen > 0 then t:add(f.payload, tvb(FIRST_HEADER, plen)) end
  local compressed = (flags % 2) == 1
  if ttype == HEADING_TYPE and not compressed and tvb(148, 2):le_uint() == 0 then
    if plen == 48 then add_robot_heading(t, tvb, FIRST_HEADER) else t:add_proto_expert_info(e_size) end
  end
  pinfo.cols.info = string.format("%s msg %d counter %d, %d bytes%s", name, tvb(2, 2):le_uint(),
                                  tvb(152, 2):le_uint(), plen, compressed and " bz2" or "")
  return len
end

local registered = nil
local function register_ports()
  local udp = DissectorTable.get("udp.port")
  if registered then udp:remove(registered, p) end
  udp:add(p.prefs.ports, p)
  registered = p.prefs.ports
end
function p.prefs_changed() register_ports() end
register_ports()
