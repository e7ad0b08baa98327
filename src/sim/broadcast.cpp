#include "twinsight/sim/broadcast.hpp"

#include <algorithm>
#include <cmath>

#include "twinsight/net/nimbro_packet.hpp"

namespace twinsight::sim {

net::RobotHeadingMsg heading_message(const HeadingMessage& m) {
  net::RobotHeadingMsg r;
  const TimeNs stamp = std::max<TimeNs>(0, m.sender_stamp_ns);
  r.stamp_sec = static_cast<std::uint32_t>(stamp / 1'000'000'000);
  r.stamp_nsec = static_cast<std::uint32_t>(stamp % 1'000'000'000);
  r.heading = static_cast<float>(m.heading_rad);
  r.orientation_pr[0] = 0.0;
  r.orientation_pr[1] = 0.0;
  r.orientation_pr[2] = std::sin(m.heading_rad / 2.0);
  r.orientation_pr[3] = std::cos(m.heading_rad / 2.0);
  r.fyaw_pr = static_cast<float>(m.heading_rad);
  return r;
}

std::vector<std::vector<std::uint8_t>> heading_datagrams(const HeadingMessage& m,
                                                         std::uint16_t msg_id,
                                                         std::uint16_t topic_msg_counter) {
  return net::encode_message(
      net::make_robot_heading_message(heading_message(m), msg_id, topic_msg_counter, true));
}

LiveHeadingSender::LiveHeadingSender(boost::asio::io_context& io, const std::vector<int>& robot_ids,
                                     const std::string& dest_address, std::uint16_t dest_port,
                                     std::uint16_t first_source_port,
                                     const std::string& local_address)
    : dest_(net::NimbroSender::make_endpoint(dest_address, dest_port)) {
  for (std::size_t i = 0; i < robot_ids.size(); ++i) {
    const auto port = first_source_port == 0 ? std::uint16_t{0}
                                             : static_cast<std::uint16_t>(first_source_port + i);
    robots_.push_back(
        Robot{robot_ids[i], std::make_unique<net::NimbroSender>(io, local_address, port)});
  }
}

void LiveHeadingSender::enqueue(const std::vector<HeadingMessage>& messages) {
  for (const auto& m : messages) {
    if (m.lost) {
      ++counters_.dropped;
      continue;
    }
    const auto it = std::upper_bound(queue_.begin(), queue_.end(), m,
                                     [](const HeadingMessage& a, const HeadingMessage& b) {
                                       return a.recv_stamp_ns < b.recv_stamp_ns;
                                     });
    queue_.insert(it, m);
  }
}

std::vector<HeadingMessage> LiveHeadingSender::take_due(TimeNs now_ns) {
  std::vector<HeadingMessage> due;
  while (!queue_.empty() && queue_.front().recv_stamp_ns <= now_ns) {
    due.push_back(queue_.front());
    queue_.pop_front();
  }
  return due;
}

bool LiveHeadingSender::send(const HeadingMessage& m) {
  const auto r = std::find_if(robots_.begin(), robots_.end(),
                              [&](const Robot& x) { return x.id == m.robot_id; });
  if (r == robots_.end()) return false;
  ++r->msg_id;
  ++r->counter;  // the reference starts its per-topic counter at 1
  if (r->sender->send(heading_datagrams(m, r->msg_id, r->counter), dest_).is_ok()) {
    ++counters_.sent;
    return true;
  }
  ++counters_.errors;
  return false;
}

int LiveHeadingSender::send_due(TimeNs now_ns) {
  int n = 0;
  for (const HeadingMessage& m : take_due(now_ns)) n += send(m) ? 1 : 0;
  return n;
}

boost::asio::ip::udp::endpoint LiveHeadingSender::source_of(int robot_id) const {
  for (const auto& r : robots_) {
    if (r.id == robot_id) return r.sender->local_endpoint();
  }
  return {};
}

}  // namespace twinsight::sim
