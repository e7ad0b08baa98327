// twinsight replay: runs the pipeline over a recording (docs/recording.md).
#include <cstdio>
#include <string>

#include "twinsight/config/reader.hpp"
#include "twinsight/eval/scorer.hpp"
#include "twinsight/replay/replay.hpp"

namespace twinsight::tools {
namespace {

void replay_usage(std::FILE* out) {
  std::fprintf(out,
      "usage: twinsight replay --rec DIR [--speed realtime|max] [--config FILE] [--out DIR]\n"
      "                        [--frames N]\n"
      "Runs the pipeline (detect, heading, foot, ground, track, identify) over a recording\n"
      "(docs/recording.md): datagrams.jsonl goes through the NimbRo reassembler and\n"
      "RobotHeading decoder into the heading store at the recorded arrival times (or\n"
      "headings.csv for a synthetic sequence); frames run at their time stamps, as fast as\n"
      "possible (max, default) or paced to the recorded speed (realtime). Deterministic.\n"
      "--out writes tracklets.csv, robots.csv, mot.txt and, when the folder has gt.csv,\n"
      "table1.md / table1.json. --config takes the processor sections, heading_store and\n"
      "heading_receiver.reassembly of a twinsight YAML file.\n");
}

}  // namespace

int cmd_replay(int argc, char** argv) {
  std::string rec, config_path, out_dir;
  replay::ReplayOptions opt;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--rec") {
        rec = next();
      } else if (a == "--config") {
        config_path = next();
      } else if (a == "--out") {
        out_dir = next();
      } else if (a == "--frames") {
        opt.max_frames = std::stoi(next());
      } else if (a == "--speed") {
        const std::string s = next();
        if (s == "max") {
          opt.speed = replay::Speed::kMax;
        } else if (s == "realtime") {
          opt.speed = replay::Speed::kRealtime;
        } else {
          throw std::invalid_argument("--speed: got '" + s + "', expected realtime or max");
        }
      } else if (a == "--help" || a == "-h") {
        replay_usage(stdout);
        return 0;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
    if (rec.empty()) throw std::invalid_argument("--rec DIR is required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight replay: %s\n", e.what());
    replay_usage(stderr);
    return 2;
  }
  try {
    pipeline::ProcessorConfig cfg;
    net::HeadingStoreConfig hcfg;
    if (!config_path.empty()) {
      const config::Map root = config::Map::load_file(config_path);
      cfg = pipeline::parse_processor_config(root);
      hcfg = net::parse_heading_store_config(root.map("heading_store"));
      const config::Map rx = root.map("heading_receiver");
      if (rx.has("reassembly")) opt.reassembly = net::parse_reassembler_config(rx.map("reassembly"));
    }
    const replay::ReplayResult r = replay::replay_recording(rec, cfg, hcfg, opt);
    std::printf("replay %s: %d frames, headings from %s (%d", rec.c_str(), r.frames,
                replay::to_string(r.headings), r.headings_fed);
    if (r.headings == replay::HeadingSource::kDatagrams) {
      std::printf(" messages from %d datagrams; %d unknown sender, %d dropped, %d bad",
                  r.decode.datagrams, r.decode.unknown_sender, r.decode.dropped,
                  r.decode.bad_message);
    }
    std::printf("), median %.2f ms per frame\n", r.run.median_frame_ms());
    if (r.scored) {
      std::printf("\n%s\n", eval::format_markdown(r.run.table, r.run.mot).c_str());
    } else {
      std::printf("no gt.csv: not scored (label it: twinsight label-export)\n");
    }
    if (!out_dir.empty()) {
      replay::write_replay_outputs(r, out_dir);
      std::printf("wrote %s/tracklets.csv, robots.csv, mot.txt%s\n", out_dir.c_str(),
                  r.scored ? ", table1.md, table1.json" : "");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight replay: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace twinsight::tools
