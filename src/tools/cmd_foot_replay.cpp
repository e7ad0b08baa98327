// `twinsight foot-replay`: the foot stage alone on the boxes of a `twinsight
// eval --out` run (eval/foot_replay.hpp), for tuning the foot keys without
// running the detector again (docs/heading_foot_geometry.md, "Method").
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/foot_replay.hpp"
#include "twinsight/tools/args.hpp"
#include "twinsight/tools/chain_config.hpp"

namespace twinsight::tools {
namespace {

void foot_replay_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: twinsight foot-replay --seq DIR --boxes ROBOT_FRAMES_CSV [--config FILE]\n"
               "                             [--out CSV] [--tolerance-px PX]\n"
               "Runs the foot stage of FILE's 'foot:' section on the detector boxes of a\n"
               "`twinsight eval --out` run (DIR_OUT/<seq>/robot_frames.csv) over the frames of\n"
               "sequence DIR, and prints the foot success rate.\n"
               "  --config FILE      as for `twinsight eval` (default: built-in defaults)\n"
               "  --out CSV          one row per box: truth, box, foot, status, error\n"
               "  --tolerance-px PX  foot success radius (default 8)\n");
}

}  // namespace

int cmd_foot_replay(int argc, char** argv) {
  std::string seq_dir, boxes_path, out_path, config_path;
  double tolerance_px = 8.0;
  const ArgsRead read =
      read_args(argc, argv, {"twinsight foot-replay", foot_replay_usage}, [&](ArgReader& a) {
        if (a.is("--seq")) {
          seq_dir = a.value();
        } else if (a.is("--boxes")) {
          boxes_path = a.value();
        } else if (a.is("--config")) {
          config_path = a.value();
        } else if (a.is("--out")) {
          out_path = a.value();
        } else if (a.is("--tolerance-px")) {
          tolerance_px = a.real(0.0, 1000.0);
        } else {
          return false;
        }
        return true;
      });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (seq_dir.empty() || boxes_path.empty()) {
    return usage_error({"twinsight foot-replay", foot_replay_usage},
                       "--seq and --boxes are required");
  }
  try {
    const ChainConfig chain = load_chain_config(config_path);
    const dataset::Sequence seq = dataset::load_sequence(seq_dir);
    const eval::FootReplay r = eval::replay_foot(seq, eval::read_foot_boxes(boxes_path),
                                                 chain.processor.foot, tolerance_px);
    if (!out_path.empty()) {
      std::ofstream os(out_path);
      if (!os) throw std::runtime_error(out_path + ": cannot write");
      eval::write_foot_replay_csv(r, os);
      if (!os) throw std::runtime_error(out_path + ": write failed");
    }
    std::printf("%s: foot within %g px %.2f %% (%d / %d counted robots; %zu boxes)\n",
                seq_dir.c_str(), tolerance_px, 100.0 * r.rate(), r.ok, r.counted, r.rows.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight foot-replay: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
