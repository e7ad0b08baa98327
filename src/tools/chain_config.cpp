#include "twinsight/tools/chain_config.hpp"

#include "twinsight/config/reader.hpp"

namespace twinsight::tools {

ChainConfig load_chain_config(const std::string& path) {
  ChainConfig c;
  if (path.empty()) return c;
  const config::Map root = config::Map::load_file(path);
  c.processor = pipeline::parse_processor_config(root);
  c.heading_store = net::parse_heading_store_config(root.map("heading_store"));
  const config::Map rx = root.map("heading_receiver");
  if (rx.has("reassembly")) c.reassembly = net::parse_reassembler_config(rx.map("reassembly"));
  return c;
}

}  // namespace twinsight::tools
