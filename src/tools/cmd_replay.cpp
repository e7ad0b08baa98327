// twinsight replay: runs the pipeline over a recording (docs/recording.md).
#include <cstdio>
#include <string>

#include "twinsight/eval/scorer.hpp"
#include "twinsight/replay/replay.hpp"
#include "twinsight/tools/args.hpp"
#include "twinsight/tools/chain_config.hpp"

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
  const CommandInfo command{"twinsight replay", replay_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--rec")) {
      rec = a.value();
    } else if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--out")) {
      out_dir = a.value();
    } else if (a.is("--frames")) {
      opt.max_frames = a.integer<int>();
    } else if (a.is("--speed")) {
      opt.speed =
          a.choice({"realtime", "max"}) == "max" ? replay::Speed::kMax : replay::Speed::kRealtime;
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (rec.empty()) return usage_error(command, "--rec DIR is required");
  try {
    const ChainConfig chain = load_chain_config(config_path);
    opt.reassembly = chain.reassembly;
    const replay::ReplayResult r = replay::replay_recording(rec, chain.processor, chain.heading_store, opt);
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
