// twinsight replay: runs the pipeline over a recording (docs/recording.md).
#include <cstdio>
#include <string>

#include "twinsight/eval/scorer.hpp"
#include "twinsight/replay/replay.hpp"
#include "twinsight/tools/chain_config.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

void print_replay(const std::string& rec, const replay::ReplayResult& r) {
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
}

}  // namespace

int cmd_replay(int argc, char** argv) {
  Command app{
      "Runs the pipeline (detect, heading, foot, ground, track, identify) over a recording\n"
      "(docs/recording.md): datagrams.jsonl goes through the NimbRo reassembler and\n"
      "RobotHeading decoder into the heading store at the recorded arrival times (or\n"
      "headings.csv for a synthetic sequence); frames run at their time stamps, as fast as\n"
      "possible (max, default) or paced to the recorded speed (realtime). Deterministic.\n"
      "--out writes tracklets.csv, robots.csv, mot.txt and, when the folder has gt.csv,\n"
      "table1.md / table1.json.",
      "twinsight replay"};
  std::string rec, config_path, out_dir;
  replay::ReplayOptions opt;
  std::string speed = "max";
  app.add_option("--rec", rec, "recording folder")->required()->type_name("DIR");
  add_config_option(app, config_path, "processor sections, heading_store, heading_receiver.reassembly");
  app.add_option("--out", out_dir, "output folder")->type_name("DIR");
  app.add_option("--frames", opt.max_frames, "frames to run at most (-1: all)");
  app.add_option("--speed", speed, "as fast as possible or paced to the recorded speed")
      ->check(CLI::IsMember({"realtime", "max"}));
  if (const auto rc = app.read(argc, argv)) return *rc;
  opt.speed = speed == "max" ? replay::Speed::kMax : replay::Speed::kRealtime;
  return app.run(2, [&] {
    const ChainConfig chain = load_chain_config(config_path);
    opt.reassembly = chain.reassembly;
    const replay::ReplayResult r =
        replay::replay_recording(rec, chain.processor, chain.heading_store, opt);
    print_replay(rec, r);
    if (!out_dir.empty()) {
      replay::write_replay_outputs(r, out_dir);
      std::printf("wrote %s/tracklets.csv, robots.csv, mot.txt%s\n", out_dir.c_str(),
                  r.scored ? ", table1.md, table1.json" : "");
    }
    return 0;
  });
}

}  // namespace twinsight::tools
