// `--config FILE` of the offline tools that run the whole chain (eval, replay,
// label-export, bench): the processor sections (pipeline::parse_processor_config),
// `heading_store` and `heading_receiver.reassembly` of a twinsight YAML file;
// other keys are left alone. Start-up only; thread-compatible.
#pragma once
#include <string>

#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::tools {

struct ChainConfig {
  pipeline::ProcessorConfig processor;
  net::HeadingStoreConfig heading_store;
  net::ReassemblerConfig reassembly;  ///< heading_receiver.reassembly (defaults when absent).
};

/// Reads `path`; an empty path gives the defaults. Throws config::ConfigError
/// (or what config::Map::load_file throws) naming the file and key.
ChainConfig load_chain_config(const std::string& path);
/// The same from YAML text; `name` stands for the file in messages.
ChainConfig load_chain_config_string(const std::string& text, const std::string& name);

}  // namespace twinsight::tools
