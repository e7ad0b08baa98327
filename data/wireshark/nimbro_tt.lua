-- Wireshark dissector: NimbRo topic transport v1 (UDP, non-FEC), as AIS-Bonn's
-- nimbro_network udp_sender sends it and twinsight's heading receiver reads it
-- (docs/nimbro.md). Fields under "nimbro_tt.". RobotHeading messages
-- (/robotmodel/robot_heading) are decoded when they travel in one datagram, plain
-- or bz2 (decompressed here, at most 64 KiB, CRCs checked).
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
f.decompressed_length = ProtoField.uint32("nimbro_tt.decompressed_length", "bz2 decompressed length", base.DEC)
f.rh_sec = ProtoField.uint32("nimbro_tt.robot_heading.stamp_sec", "stamp.sec", base.DEC)
f.rh_nsec = ProtoField.uint32("nimbro_tt.robot_heading.stamp_nsec", "stamp.nsec", base.DEC)
f.rh_heading = ProtoField.float("nimbro_tt.robot_heading.heading", "heading (rad)")
f.rh_qx = ProtoField.double("nimbro_tt.robot_heading.orientation_x", "orientationPR.x")
f.rh_qy = ProtoField.double("nimbro_tt.robot_heading.orientation_y", "orientationPR.y")
f.rh_qz = ProtoField.double("nimbro_tt.robot_heading.orientation_z", "orientationPR.z")
f.rh_qw = ProtoField.double("nimbro_tt.robot_heading.orientation_w", "orientationPR.w")
f.rh_fyaw = ProtoField.float("nimbro_tt.robot_heading.fyaw", "FYawPR (rad)")

-- A malformed-packet note "nimbro_tt.<name>" (an error unless `severity` says otherwise).
local function malformed(name, text, severity)
  return ProtoExpert.new("nimbro_tt." .. name, text, expert.group.MALFORMED,
                         severity or expert.severity.ERROR)
end
local e_short = malformed("too_short", "Shorter than its header")
local e_long = malformed("too_long", "Longer than 1444 bytes")
local e_name = malformed("bad_name", "Name not NUL-terminated within 64 bytes")
local e_size = malformed("bad_heading_size", "RobotHeading is not 48 bytes", expert.severity.WARN)
local e_bz2 = malformed("bz2_error", "bz2 payload does not decompress")
p.experts = { e_short, e_long, e_name, e_size, e_bz2 }
local MAX_DECOMPRESSED = 65536

p.prefs.ports = Pref.range("UDP ports", "17001,5050", "UDP ports of heading datagrams", 65535)

-- A NUL-padded name field: the text before the first NUL, and whether it had one.
local function padded_name(tvb, offset)
  local raw = tvb:raw(offset, 64)
  local nul = raw:find("\0", 1, true)
  if not nul then return raw, false end
  return raw:sub(1, nul - 1), true
end

-- ---- bz2 (bzip2 stream) decompression, for the payload of a single-datagram message ------
-- Plain Lua 5.2 (bit32); the output is bounded (max_out bytes) and every block's CRC and the
-- stream CRC are checked. Errors are raised as strings (the caller uses pcall).

local band, bor, bxor, lshift, rshift = bit32.band, bit32.bor, bit32.bxor, bit32.lshift, bit32.rshift

local crc_table = {}
for i = 0, 255 do
  local c = lshift(i, 24)
  for _ = 1, 8 do
    if band(c, 0x80000000) ~= 0 then c = bxor(lshift(c, 1), 0x04c11db7) else c = lshift(c, 1) end
  end
  crc_table[i] = band(c, 0xffffffff)
end

-- A canonical Huffman table (bzip2's code assignment) from the code lengths of 0-based symbols.
local function huffman_table(lens)
  local min_len, max_len = 32, 0
  for _, l in ipairs(lens) do
    if l < min_len then min_len = l end
    if l > max_len then max_len = l end
  end
  local perm, count = {}, {}
  for l = min_len, max_len do
    count[l] = 0
    for s, ls in ipairs(lens) do
      if ls == l then perm[#perm + 1] = s - 1; count[l] = count[l] + 1 end
    end
  end
  local limit, base = {}, {}
  local code, index = 0, 0
  for l = min_len, max_len do
    base[l] = index - code
    code = code + count[l]
    index = index + count[l]
    limit[l] = code - 1
    code = code * 2
  end
  return { min_len = min_len, max_len = max_len, limit = limit, base = base, perm = perm }
end

local function bz2_decompress(s, max_out)
  local pos, n = 1, #s
  local buf, cnt = 0, 0
  local function bits(k)  -- the next k (<= 24) bits, most significant first
    while cnt < k do
      if pos > n then error("bz2: truncated", 0) end
      buf = buf * 256 + s:byte(pos)
      pos = pos + 1
      cnt = cnt + 8
    end
    cnt = cnt - k
    local d = 2 ^ cnt
    local v = math.floor(buf / d)
    buf = buf % d
    return v
  end
  local function decode(t)
    local l = t.min_len
    local v = bits(l)
    while v > t.limit[l] do
      l = l + 1
      if l > t.max_len then error("bz2: bad Huffman code", 0) end
      v = v * 2 + bits(1)
    end
    return t.perm[v + t.base[l] + 1]
  end

  if bits(8) ~= 0x42 or bits(8) ~= 0x5a or bits(8) ~= 0x68 then error("bz2: no BZh header", 0) end
  local level = bits(8) - 0x30
  if level < 1 or level > 9 then error("bz2: bad block size", 0) end
  -- A block of n symbols decodes to at least 4n/5 bytes: bound it by max_out too.
  local block_bound = math.min(level * 100000, math.floor(max_out * 5 / 4) + 5)
  local out, total, combined = {}, 0, 0
  while true do
    local m1, m2 = bits(24), bits(24)
    if m1 == 0x177245 and m2 == 0x385090 then
      local crc = bits(16) * 65536 + bits(16)
      if crc ~= combined then error("bz2: stream CRC mismatch", 0) end
      if pos <= n then error("bz2: trailing data", 0) end
      return table.concat(out)
    end
    if m1 ~= 0x314159 or m2 ~= 0x265359 then error("bz2: bad block magic", 0) end
    local block_crc = bits(16) * 65536 + bits(16)
    if bits(1) ~= 0 then error("bz2: randomised block", 0) end
    local orig_ptr = bits(24)
    local used, seq = bits(16), {}
    for i = 0, 15 do
      if band(used, lshift(1, 15 - i)) ~= 0 then
        local w = bits(16)
        for j = 0, 15 do
          if band(w, lshift(1, 15 - j)) ~= 0 then seq[#seq + 1] = i * 16 + j end
        end
      end
    end
    if #seq == 0 then error("bz2: no symbols", 0) end
    local alpha = #seq + 2
    local groups = bits(3)
    if groups < 2 or groups > 6 then error("bz2: bad group count", 0) end
    local nsel = bits(15)
    if nsel < 1 then error("bz2: no selectors", 0) end
    local order, selectors = {}, {}
    for g = 1, groups do order[g] = g - 1 end
    for i = 1, nsel do
      local j = 1
      while bits(1) == 1 do
        j = j + 1
        if j > groups then error("bz2: bad selector", 0) end
      end
      local v = table.remove(order, j)
      table.insert(order, 1, v)
      selectors[i] = v
    end
    local tables = {}
    for g = 1, groups do
      local lens, len = {}, bits(5)
      for sym = 1, alpha do
        while true do
          if len < 1 or len > 20 then error("bz2: bad code length", 0) end
          if bits(1) == 0 then break end
          if bits(1) == 0 then len = len + 1 else len = len - 1 end
        end
        lens[sym] = len
      end
      tables[g] = huffman_table(lens)
    end
    -- Huffman -> run-length of zeros (RUNA/RUNB) -> move-to-front -> the BWT block.
    local mtf, block, counts = {}, {}, {}
    for i, b in ipairs(seq) do mtf[i] = b end
    for b = 0, 255 do counts[b] = 0 end
    local nblock, sel, left, t = 0, 0, 0, nil
    local run, weight = 0, 1
    local eob = alpha - 1
    while true do
      if left == 0 then
        sel = sel + 1
        if sel > nsel then error("bz2: selectors exhausted", 0) end
        t = tables[selectors[sel] + 1]
        left = 50
      end
      left = left - 1
      local sym = decode(t)
      if sym <= 1 then
        if run == 0 then weight = 1 end
        run = run + (sym + 1) * weight
        weight = weight * 2
        if nblock + run > block_bound then error("bz2: block too large", 0) end
      else
        if run > 0 then
          local b = mtf[1]
          for _ = 1, run do nblock = nblock + 1; block[nblock] = b end
          counts[b] = counts[b] + run
          run = 0
        end
        if sym == eob then break end
        local b = table.remove(mtf, sym)  -- MTF index sym - 1, 1-based
        table.insert(mtf, 1, b)
        nblock = nblock + 1
        if nblock > block_bound then error("bz2: block too large", 0) end
        block[nblock] = b
        counts[b] = counts[b] + 1
      end
    end
    if orig_ptr >= nblock then error("bz2: bad origin pointer", 0) end
    -- Inverse BWT (0-based positions), then the initial run-length coding, then the CRC.
    local next_pos, cum = {}, {}
    local sum = 0
    for b = 0, 255 do cum[b] = sum; sum = sum + counts[b] end
    for i = 0, nblock - 1 do
      local b = block[i + 1]
      next_pos[cum[b]] = i
      cum[b] = cum[b] + 1
    end
    local p = next_pos[orig_ptr]
    local crc, last, same = 0xffffffff, -1, 0
    local chunk = {}
    local function emit(c)
      total = total + 1
      if total > max_out then error("bz2: output larger than " .. max_out .. " bytes", 0) end
      crc = bxor(band(lshift(crc, 8), 0xffffffff), crc_table[bxor(rshift(crc, 24), c)])
      chunk[#chunk + 1] = string.char(c)
    end
    for _ = 1, nblock do
      local c = block[p + 1]
      p = next_pos[p]
      if same == 4 then
        for _ = 1, c do emit(last) end
        same, last = 0, -1
      else
        emit(c)
        if c == last then same = same + 1 else last, same = c, 1 end
      end
    end
    crc = band(bxor(crc, 0xffffffff), 0xffffffff)
    if crc ~= block_crc then error("bz2: block CRC mismatch", 0) end
    combined = band(bxor(bor(band(lshift(combined, 1), 0xffffffff), rshift(combined, 31)), crc), 0xffffffff)
    out[#out + 1] = table.concat(chunk)
  end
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
  if tvb(148, 2):le_uint() == 0 and plen > 0 then  -- the whole message is in this datagram
    local msg, moff, mlen = tvb, FIRST_HEADER, plen
    if compressed then
      local ok, raw = pcall(bz2_decompress, tvb:raw(FIRST_HEADER, plen), MAX_DECOMPRESSED)
      if ok then
        t:add(f.decompressed_length, tvb(FIRST_HEADER, plen), #raw)
        mlen = #raw
        if mlen > 0 then msg, moff = ByteArray.new(raw, true):tvb("bz2 decompressed"), 0 end
      else
        t:add_proto_expert_info(e_bz2, raw)
        msg = nil
      end
    end
    if msg and ttype == HEADING_TYPE then
      if mlen == 48 then add_robot_heading(t, msg, moff) else t:add_proto_expert_info(e_size) end
    end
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
