#include "twinsight/net/joint_state.hpp"

#include <bit>

namespace twinsight::net {
namespace {

/// Bounds-checked little-endian reader over one payload.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> b) : b_(b) {}
  bool u32(std::uint32_t& v) {
    if (b_.size() - pos_ < 4) return false;
    v = load_u32_le(b_.data() + pos_);
    pos_ += 4;
    return true;
  }
  JointStateResult string(std::string& s) {
    std::uint32_t n = 0;
    if (!u32(n)) return JointStateResult::kTruncated;
    if (n > kMaxJointStringBytes) return JointStateResult::kTooLarge;
    if (b_.size() - pos_ < n) return JointStateResult::kTruncated;
    s.assign(reinterpret_cast<const char*>(b_.data() + pos_), n);
    pos_ += n;
    return JointStateResult::kOk;
  }
  JointStateResult strings(std::vector<std::string>& v) {
    std::uint32_t n = 0;
    if (!u32(n)) return JointStateResult::kTruncated;
    if (n > kMaxJoints) return JointStateResult::kTooLarge;
    v.assign(n, {});
    for (std::string& s : v) {
      if (const JointStateResult r = string(s); r != JointStateResult::kOk) return r;
    }
    return JointStateResult::kOk;
  }
  JointStateResult doubles(std::vector<double>& v) {
    std::uint32_t n = 0;
    if (!u32(n)) return JointStateResult::kTruncated;
    if (n > kMaxJoints) return JointStateResult::kTooLarge;
    if ((b_.size() - pos_) / 8 < n) return JointStateResult::kTruncated;
    v.resize(n);
    for (double& d : v) {
      d = std::bit_cast<double>(load_u64_le(b_.data() + pos_));
      pos_ += 8;
    }
    return JointStateResult::kOk;
  }
  [[nodiscard]] bool at_end() const { return pos_ == b_.size(); }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
};

void put_u32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  const std::size_t at = b.size();
  b.resize(at + 4);
  store_u32_le(b.data() + at, v);
}
void put_string(std::vector<std::uint8_t>& b, const std::string& s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b.insert(b.end(), s.begin(), s.end());
}
void put_doubles(std::vector<std::uint8_t>& b, const std::vector<double>& v) {
  put_u32(b, static_cast<std::uint32_t>(v.size()));
  for (double d : v) {
    const std::size_t at = b.size();
    b.resize(at + 8);
    store_u64_le(b.data() + at, std::bit_cast<std::uint64_t>(d));
  }
}

bool size_ok(const std::vector<double>& v, std::size_t names) {
  return v.empty() || v.size() == names;
}

}  // namespace

const char* to_string(JointStateResult r) {
  switch (r) {
    case JointStateResult::kOk: return "ok";
    case JointStateResult::kTruncated: return "truncated";
    case JointStateResult::kTrailingBytes: return "trailing_bytes";
    case JointStateResult::kBadStamp: return "bad_stamp";
    case JointStateResult::kTooLarge: return "too_large";
    case JointStateResult::kSizeMismatch: return "size_mismatch";
  }
  return "unknown";
}

std::vector<std::uint8_t> serialize(const JointStateMsg& m) {
  std::vector<std::uint8_t> b;
  put_u32(b, m.seq);
  put_u32(b, m.stamp_sec);
  put_u32(b, m.stamp_nsec);
  put_string(b, m.frame_id);
  put_u32(b, static_cast<std::uint32_t>(m.name.size()));
  for (const std::string& n : m.name) put_string(b, n);
  put_doubles(b, m.position);
  put_doubles(b, m.velocity);
  put_doubles(b, m.effort);
  return b;
}

JointStateResult deserialize(std::span<const std::uint8_t> bytes, JointStateMsg& out) {
  Reader r(bytes);
  JointStateMsg m;
  if (!r.u32(m.seq) || !r.u32(m.stamp_sec) || !r.u32(m.stamp_nsec)) {
    return JointStateResult::kTruncated;
  }
  JointStateResult res = r.string(m.frame_id);
  if (res == JointStateResult::kOk) res = r.strings(m.name);
  if (res == JointStateResult::kOk) res = r.doubles(m.position);
  if (res == JointStateResult::kOk) res = r.doubles(m.velocity);
  if (res == JointStateResult::kOk) res = r.doubles(m.effort);
  if (res != JointStateResult::kOk) return res;
  if (!r.at_end()) return JointStateResult::kTrailingBytes;
  if (m.stamp_nsec >= 1'000'000'000U) return JointStateResult::kBadStamp;
  const std::size_t n = m.name.size();
  if (!size_ok(m.position, n) || !size_ok(m.velocity, n) || !size_ok(m.effort, n)) {
    return JointStateResult::kSizeMismatch;
  }
  out = std::move(m);
  return JointStateResult::kOk;
}

OutgoingMessage make_joint_state_message(const JointStateMsg& m, std::uint16_t msg_id,
                                         std::uint16_t topic_msg_counter, bool compress_bz2) {
  OutgoingMessage o;
  o.topic = std::string(kJointStateTopic);
  o.type = std::string(kJointStateType);
  o.md5 = kJointStateMd5;
  o.msg_id = msg_id;
  o.topic_msg_counter = topic_msg_counter;
  o.compress_bz2 = compress_bz2;
  o.payload = serialize(m);
  return o;
}

std::optional<double> joint_position(const JointStateMsg& m, std::string_view joint) {
  if (m.position.size() != m.name.size()) return std::nullopt;
  for (std::size_t i = 0; i < m.name.size(); ++i) {
    if (m.name[i] == joint) return m.position[i];
  }
  return std::nullopt;
}

}  // namespace twinsight::net
