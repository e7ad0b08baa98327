#include "twinsight/pose/listen.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_packet.hpp"
#include "twinsight/pose/pose_receiver.hpp"

namespace twinsight::pose {

int run_listen(const ListenOptions& options, std::FILE* out, std::FILE* err, bool handle_signals,
               const std::function<void()>& on_ready) {
  TeamKey key;
  try {
    key = load_team_key(options.key_file);
  } catch (const KeyError& e) {
    std::fprintf(err, "listen: %s\n", e.what());
    return 1;
  }
  boost::asio::io_context io;
  long accepted = 0;
  PoseReceiverConfig rc;
  rc.group = options.group;
  rc.port = options.port;
  rc.interface_address = options.interface_address;
  PoseReceiver receiver(io, rc, key, [&](const PosePacket& p, const std::string& /*from*/) {
    const std::string line = options.json ? to_json(p) + "\n" : to_text(p);
    std::fputs(line.c_str(), out);
    std::fflush(out);
    ++accepted;
    if (options.count > 0 && accepted >= options.count) io.stop();
  });
  const Status s = receiver.open();
  if (!s.is_ok()) {
    std::fprintf(err, "listen: %s\n", s.message.c_str());
    return 1;
  }
  boost::asio::steady_timer timer(io);
  if (options.timeout_s > 0.0) {
    timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options.timeout_s)));
    timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) io.stop();
    });
  }
  boost::asio::signal_set signals(io);
  if (handle_signals) {
    signals.add(SIGINT);
    signals.add(SIGTERM);
    signals.async_wait([&](const boost::system::error_code& ec, int) {
      if (!ec) io.stop();
    });
  }
  if (on_ready) boost::asio::post(io, on_ready);
  io.run();
  receiver.close();
  std::fprintf(err, "listen: %s\n", format_counters(receiver.counters()).c_str());
  return 0;
}

}  // namespace twinsight::pose
