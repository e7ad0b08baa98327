#include "twinsight/tools/chain_config.hpp"

#include "twinsight/config/reader.hpp"

namespace twinsight::tools {

namespace {

ChainConfig chain_of(const config::Map& root) {
  ChainConfig c;
  c.processor = pipeline::parse_processor_config(root);
  c.heading_store = net::parse_heading_store_config(root.map("heading_store"));
  const config::Map rx = root.map("heading_receiver");
  if (rx.has("reassembly")) c.reassembly = net::parse_reassembler_config(rx.map("reassembly"));
  return c;
}

}  // namespace

ChainConfig load_chain_config(const std::string& path) {
  if (path.empty()) return {};
  return chain_of(config::Map::load_file(path));
}

ChainConfig load_chain_config_string(const std::string& text, const std::string& name) {
  return chain_of(config::Map::load_string(text, name));
}

}  // namespace twinsight::tools
