// twinsight label-export: candidate boxes of a recording in the trainer's CSV
// label format (docs/recording.md), to be corrected by hand.
#include <cstdio>
#include <fstream>
#include <string>

#include "twinsight/replay/label_export.hpp"
#include "twinsight/tools/args.hpp"
#include "twinsight/tools/chain_config.hpp"

namespace twinsight::tools {
namespace {

void label_export_usage(std::FILE* out) {
  std::fprintf(out,
      "usage: twinsight label-export --rec DIR --out LABELS.csv [--config FILE] [--every N]\n"
      "                              [--correct-with-truth]\n"
      "Runs detector, tracker and identifier over a recording and writes one row per\n"
      "detection: image_path,x,y,w,h,label,rel_heading_rad,heading_source,robot_id,score\n"
      "(heading from the identified robot's broadcast heading, else the heading SVM's).\n"
      "Correct the file by hand (fix or delete boxes, add missed robots, label fallen\n"
      "ones), then train: twinsight train-detector --csv F / train-heading --csv F, or\n"
      "scripts/retrain. --every N exports every N-th frame. --correct-with-truth\n"
      "(synthetic recordings with gt.csv only) simulates the hand correction from the\n"
      "ground truth.\n");
}

}  // namespace

int cmd_label_export(int argc, char** argv) {
  std::string rec, out, config_path;
  replay::LabelExportOptions opt;
  const CommandInfo command{"twinsight label-export", label_export_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--rec")) {
      rec = a.value();
    } else if (a.is("--out")) {
      out = a.value();
    } else if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--every")) {
      opt.every_nth_frame = a.integer<int>(1);
    } else if (a.is("--correct-with-truth")) {
      opt.correct_with_truth = true;
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (rec.empty() || out.empty()) return usage_error(command, "--rec and --out are required");
  try {
    const ChainConfig chain = load_chain_config(config_path);
    opt.reassembly = chain.reassembly;
    const replay::LabelExportResult r = replay::export_labels(rec, out, chain.processor, chain.heading_store, opt);
    std::ofstream f(out);
    f << r.csv;
    if (!f) throw std::runtime_error(out + ": cannot write");
    std::printf("%s: %d frames, %d boxes (heading from broadcast %d, svm %d, truth %d, none %d)",
                out.c_str(), r.frames, r.boxes, r.from_broadcast, r.from_svm, r.from_truth,
                r.without_heading);
    if (opt.correct_with_truth) {
      std::printf("; simulated correction: %d false detections removed, %d missed robots added",
                  r.removed_by_truth, r.added_from_truth);
    }
    std::printf("\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight label-export: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace twinsight::tools
