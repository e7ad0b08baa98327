// `twinsight eval-mot`: scores MOTChallenge results against ground truth
// (CLEAR MOT, IDF1, HOTA; see metrics/mot_metrics.hpp) and prints the metrics
// table, or JSON (metrics/mot_json.hpp), per sequence and COMBINED.
#include <cstdio>
#include <string>
#include <vector>

#include "twinsight/metrics/mot_json.hpp"
#include "twinsight/metrics/mot_layout.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

std::string seq_name(const std::string& gt_path) {
  // .../<seq>/gt/gt.txt or .../<seq>/gt.txt -> <seq>
  std::string p = gt_path;
  for (int k = 0; k < 3; ++k) {
    const auto slash = p.find_last_of('/');
    if (slash == std::string::npos) break;
    const std::string last = p.substr(slash + 1);
    p = p.substr(0, slash);
    if (last != "gt" && last != "gt.txt") return last;
  }
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

struct EvalMotArgs {
  std::vector<std::string> files;  ///< GT RESULT pairs.
  std::string gt_root;
  std::string res_root;
  std::string seqmap;
  metrics::MotEvalOptions options;
  std::string mt_convention = "devkit";
  int decimals = 1;
  bool json = false;
};

void add_eval_mot_options(CLI::App& app, EvalMotArgs& args) {
  app.add_option("GT_RESULT", args.files, "pairs of ground truth and result files");
  app.add_option("--gt-root", args.gt_root, "MOTChallenge folder: DIR/SEQ/gt/gt.txt for each SEQ")
      ->type_name("DIR");
  app.add_option("--res-root", args.res_root, "results DIR/SEQ.txt")->type_name("DIR");
  app.add_option("--seqmap", args.seqmap,
                 "sequences to score (header 'name', one per line); default: all")
      ->type_name("FILE");
  app.add_option("--iou", args.options.iou_threshold, "match threshold on IoU, in (0, 1]")
      ->check(CLI::Range(1e-9, 1.0));
  app.add_option("--min-visibility", args.options.min_visibility,
                 "MOT16/17 ground truth below visibility V is ignored")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--mt-convention", args.mt_convention,
                 "MT/PT/ML rule: devkit (the MOTChallenge devkit's CLEAR_MOT_HUN.m) or "
                 "motmetrics (py-motmetrics)")
      ->check(CLI::IsMember({"devkit", "motmetrics"}));
  app.add_option("--decimals", args.decimals, "digits after the percent point")
      ->check(CLI::Range(0, 8));
  app.add_flag("--json", args.json, "print JSON (fractions, not percent) instead of the table");
}

/// Empty when the inputs are one of the two forms, else what is wrong.
std::string check_inputs(const EvalMotArgs& args) {
  const bool folders = !args.gt_root.empty() || !args.res_root.empty() || !args.seqmap.empty();
  if (folders && (args.gt_root.empty() || args.res_root.empty() || !args.files.empty())) {
    return "--gt-root and --res-root go together, without GT RESULT files";
  }
  if (!folders && (args.files.empty() || args.files.size() % 2 != 0)) {
    return "give GT RESULT pairs of files, or --gt-root and --res-root";
  }
  return "";
}

/// The sequences to score, from GT RESULT pairs or the benchmark folders.
std::vector<metrics::SequenceFiles> sequences_of(const EvalMotArgs& args) {
  if (!args.gt_root.empty()) {
    return metrics::list_sequences(args.gt_root, args.res_root, args.seqmap);
  }
  std::vector<metrics::SequenceFiles> seqs;
  for (std::size_t k = 0; k + 1 < args.files.size(); k += 2) {
    seqs.push_back({seq_name(args.files[k]), args.files[k], args.files[k + 1]});
  }
  return seqs;
}

}  // namespace

int cmd_eval_mot(int argc, char** argv) {
  Command app{
      "Prints IDF1 IDP IDR Rcll Prcn GT MT PT ML FP FN IDs FM MOTA MOTP HOTA DetA AssA\n"
      "per sequence and, for several, COMBINED (TrackEval's way: summed counts, AssA\n"
      "weighted by TP per alpha). MOTP = mean 1 - IoU.\n"
      "MOT16/17/20 ground truth (9 columns) is preprocessed like the devkit.",
      "twinsight eval-mot"};
  EvalMotArgs args;
  add_eval_mot_options(app, args);
  if (const auto rc = app.read(argc, argv, [&] { return check_inputs(args); })) return *rc;
  args.options.mt_convention = args.mt_convention == "motmetrics"
                                   ? metrics::MtConvention::kMotmetrics
                                   : metrics::MtConvention::kDevkit;
  return app.run(1, [&] {
    std::vector<metrics::SequenceReport> reports;
    for (const metrics::SequenceFiles& s : sequences_of(args)) {
      reports.push_back(metrics::evaluate_sequence(s.name, metrics::read_mot_file(s.gt_path),
                                                   metrics::read_mot_file(s.result_path),
                                                   args.options));
    }
    if (args.json) {
      std::printf("%s\n", metrics::format_mot_json(reports, args.options).c_str());
    } else {
      std::fputs(metrics::format_table(reports, args.decimals).c_str(), stdout);
    }
    return 0;
  });
}

}  // namespace twinsight::tools
