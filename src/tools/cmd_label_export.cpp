// twinsight label-export: candidate boxes of a recording in the trainer's CSV
// label format (docs/recording.md), to be corrected by hand.
#include <cstdio>
#include <fstream>
#include <string>

#include "twinsight/replay/label_export.hpp"
#include "twinsight/tools/chain_config.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

void print_export(const std::string& out, const replay::LabelExportResult& r, bool corrected) {
  std::printf("%s: %d frames, %d boxes (heading from broadcast %d, svm %d, truth %d, none %d)",
              out.c_str(), r.frames, r.boxes, r.from_broadcast, r.from_svm, r.from_truth,
              r.without_heading);
  if (corrected) {
    std::printf("; simulated correction: %d false detections removed, %d missed robots added",
                r.removed_by_truth, r.added_from_truth);
  }
  std::printf("\n");
}

}  // namespace

int cmd_label_export(int argc, char** argv) {
  Command app{
      "Runs detector, tracker and identifier over a recording and writes one row per\n"
      "detection: image_path,x,y,w,h,label,rel_heading_rad,heading_source,robot_id,score\n"
      "(heading from the identified robot's broadcast heading, else the heading SVM's).\n"
      "Correct the file by hand (fix or delete boxes, add missed robots, label fallen\n"
      "ones), then train: twinsight train-detector --csv F / train-heading --csv F, or\n"
      "scripts/retrain.",
      "twinsight label-export"};
  std::string rec, out, config_path;
  replay::LabelExportOptions opt;
  app.add_option("--rec", rec, "recording folder")->required()->type_name("DIR");
  app.add_option("--out", out, "label file to write")->required()->type_name("LABELS.csv");
  add_config_option(app, config_path, "processor sections, heading_store, heading_receiver.reassembly");
  app.add_option("--every", opt.every_nth_frame, "export every N-th frame")
      ->check(CLI::PositiveNumber);
  app.add_flag("--correct-with-truth", opt.correct_with_truth,
               "synthetic recordings with gt.csv only: simulate the hand correction from the "
               "ground truth");
  if (const auto rc = app.read(argc, argv)) return *rc;
  return app.run(2, [&] {
    const ChainConfig chain = load_chain_config(config_path);
    opt.reassembly = chain.reassembly;
    const replay::LabelExportResult r =
        replay::export_labels(rec, out, chain.processor, chain.heading_store, opt);
    std::ofstream f(out);
    f << r.csv;
    if (!f) throw std::runtime_error(out + ": cannot write");
    print_export(out, r, opt.correct_with_truth);
    return 0;
  });
}

}  // namespace twinsight::tools
