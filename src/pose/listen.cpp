#include "twinsight/pose/listen.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_packet.hpp"
#include "twinsight/pose/pose_receiver.hpp"

namespace twinsight::pose {

const char* const kListenUsage =
    "usage: twinsight listen --key FILE [--group G] [--port P] [--interface ADDR]\n"
    "                        [--count N] [--timeout-s S] [--json]\n"
    "Prints the fused-pose packets multicast by twinsight daemons (docs/pose_packet.md).\n"
    "Only packets with a valid MAC under the team key and a fresh sequence number are shown;\n"
    "rejects are counted by reason and reported at the end (stderr).\n"
    "  --key FILE        team key file (hex or raw, >= 16 bytes, mode 0600)\n"
    "  --group G         multicast group (default 239.255.43.21)\n"
    "  --port P          UDP port (default 17010)\n"
    "  --interface ADDR  join on the interface with this IPv4 address (default 127.0.0.1;\n"
    "                    '' = chosen by the system)\n"
    "  --count N         exit after N accepted packets (default: no limit)\n"
    "  --timeout-s S     exit after S seconds (default: no limit)\n"
    "  --json            one JSON object per packet instead of one text line per robot\n"
    "Exits 0 after N packets, the timeout or SIGINT; 1 on a start-up error; 2 on bad usage.\n";

namespace {

bool parse_long(const char* s, long min, long max, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < min || v > max) return false;
  out = v;
  return true;
}

bool parse_double(const char* s, double min, double max, double& out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v) || v < min || v > max) {
    return false;
  }
  out = v;
  return true;
}

}  // namespace

std::string parse_listen_args(int argc, char** argv, ListenOptions& out) {
  ListenOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
      continue;
    }
    if (a == "--json") {
      o.json = true;
      continue;
    }
    const bool takes_value = a == "--group" || a == "--port" || a == "--interface" ||
                             a == "--key" || a == "--count" || a == "--timeout-s";
    if (!takes_value) return "unknown option '" + std::string(a) + "'";
    if (i + 1 >= argc) return "option " + std::string(a) + " needs a value";
    const char* v = argv[++i];
    long n = 0;
    if (a == "--group") {
      o.group = v;
    } else if (a == "--interface") {
      o.interface_address = v;
    } else if (a == "--key") {
      o.key_file = v;
    } else if (a == "--port") {
      if (!parse_long(v, 1, 65535, n)) {
        return "--port: got '" + std::string(v) + "', expected an integer in [1, 65535]";
      }
      o.port = static_cast<int>(n);
    } else if (a == "--count") {
      if (!parse_long(v, 0, 1L << 40, n)) {
        return "--count: got '" + std::string(v) + "', expected an integer >= 0";
      }
      o.count = n;
    } else {
      if (!parse_double(v, 0.0, 1e7, o.timeout_s)) {
        return "--timeout-s: got '" + std::string(v) + "', expected a number of seconds >= 0";
      }
    }
  }
  if (!o.help && o.key_file.empty()) return "--key FILE is required (the team key)";
  out = o;
  return "";
}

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
