// `twinsight foot-replay`: the foot stage alone on the boxes of a `twinsight
// eval --out` run (eval/foot_replay.hpp), for tuning the foot keys without
// running the detector again (docs/heading_foot_geometry.md, "Method").
#include <cstdio>
#include <fstream>
#include <string>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/foot_replay.hpp"
#include "twinsight/tools/chain_config.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

struct FootReplayArgs {
  std::string seq_dir, boxes_path, out_path, config_path;
  double tolerance_px = 8.0;
  bool json = false;
};

void write_rows(const eval::FootReplay& r, const std::string& path) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error(path + ": cannot write");
  eval::write_foot_replay_csv(r, os);
  if (!os) throw std::runtime_error(path + ": write failed");
}

void report(const FootReplayArgs& a, const eval::FootReplay& r) {
  if (a.json) {
    print_json({{"seq", a.seq_dir},
                {"tolerance_px", a.tolerance_px},
                {"foot_rate", r.rate()},
                {"ok", r.ok},
                {"counted", r.counted},
                {"boxes", r.rows.size()}});
    return;
  }
  std::printf("%s: foot within %g px %.2f %% (%d / %d counted robots; %zu boxes)\n",
              a.seq_dir.c_str(), a.tolerance_px, 100.0 * r.rate(), r.ok, r.counted,
              r.rows.size());
}

}  // namespace

int cmd_foot_replay(int argc, char** argv) {
  Command app{
      "Runs the foot stage of FILE's 'foot:' section on the detector boxes of a\n"
      "`twinsight eval --out` run (DIR_OUT/<seq>/robot_frames.csv) over the frames of\n"
      "sequence DIR, and prints the foot success rate.",
      "twinsight foot-replay"};
  FootReplayArgs a;
  app.add_option("--seq", a.seq_dir, "sequence folder")->required()->type_name("DIR");
  app.add_option("--boxes", a.boxes_path, "robot_frames.csv of an eval run")
      ->required()
      ->type_name("ROBOT_FRAMES_CSV");
  add_config_option(app, a.config_path, "as for `twinsight eval` (default: built-in defaults)");
  app.add_option("--out", a.out_path, "one row per box: truth, box, foot, status, error")
      ->type_name("CSV");
  app.add_option("--tolerance-px", a.tolerance_px, "foot success radius")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_flag("--json", a.json, "print the figures as JSON");
  if (const auto rc = app.read(argc, argv)) return *rc;
  return app.run(1, [&] {
    const ChainConfig chain = load_chain_config(a.config_path);
    const dataset::Sequence seq = dataset::load_sequence(a.seq_dir);
    const eval::FootReplay r = eval::replay_foot(seq, eval::read_foot_boxes(a.boxes_path),
                                                 chain.processor.foot, a.tolerance_px);
    if (!a.out_path.empty()) write_rows(r, a.out_path);
    report(a, r);
    return 0;
  });
}

}  // namespace twinsight::tools
