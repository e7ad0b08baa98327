// `twinsight eval-mot`: scores MOTChallenge results against ground truth
// (CLEAR MOT, IDF1, HOTA; see metrics/mot_metrics.hpp) and prints the metrics
// table, or JSON (metrics/mot_json.hpp), per sequence and COMBINED.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "twinsight/metrics/mot_json.hpp"
#include "twinsight/metrics/mot_layout.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void eval_mot_usage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: twinsight eval-mot GT RESULT [GT RESULT ...] [options]\n"
      "       twinsight eval-mot --gt-root DIR --res-root DIR [--seqmap FILE] [options]\n"
      "  Prints IDF1 IDP IDR Rcll Prcn GT MT PT ML FP FN IDs FM MOTA MOTP HOTA DetA AssA\n"
      "  per sequence and, for several, COMBINED (TrackEval's way: summed counts, AssA\n"
      "  weighted by TP per alpha). MOTP = mean 1 - IoU.\n"
      "  MOT16/17/20 ground truth (9 columns) is preprocessed like the devkit.\n"
      "  --gt-root DIR   MOTChallenge folder: DIR/SEQ/gt/gt.txt for each SEQ\n"
      "  --res-root DIR  results DIR/SEQ.txt\n"
      "  --seqmap FILE   sequences to score (header 'name', one per line); default: all\n"
      "  --iou T         match threshold on IoU (default 0.5)\n"
      "  --min-visibility V  MOT16/17 ground truth below visibility V is ignored (default 0)\n"
      "  --mt-convention devkit|motmetrics  MT/PT/ML rule (default devkit: the MOTChallenge\n"
      "                  devkit's CLEAR_MOT_HUN.m; motmetrics: py-motmetrics)\n"
      "  --decimals N    digits after the percent point (default 1)\n"
      "  --json          print JSON (fractions, not percent) instead of the table\n");
}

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

metrics::MtConvention parse_mt_convention(ArgReader& a) {
  const std::string v = a.choice({"devkit", "motmetrics"});
  return v == "motmetrics" ? metrics::MtConvention::kMotmetrics : metrics::MtConvention::kDevkit;
}

struct EvalMotArgs {
  std::vector<std::string> files;  ///< GT RESULT pairs.
  std::string gt_root;
  std::string res_root;
  std::string seqmap;
  metrics::MotEvalOptions options;
  int decimals = 1;
  bool json = false;
};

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
  EvalMotArgs args;
  const CommandInfo command{"twinsight eval-mot", eval_mot_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--iou")) {
      args.options.iou_threshold = a.real(1e-9, 1.0);  // (0, 1]
    } else if (a.is("--min-visibility")) {
      args.options.min_visibility = a.real(0.0, 1.0);
    } else if (a.is("--mt-convention")) {
      args.options.mt_convention = parse_mt_convention(a);
    } else if (a.is("--decimals")) {
      args.decimals = a.integer(0, 8);
    } else if (a.is("--json")) {
      args.json = true;
    } else if (a.is("--gt-root")) {
      args.gt_root = a.value();
    } else if (a.is("--res-root")) {
      args.res_root = a.value();
    } else if (a.is("--seqmap")) {
      args.seqmap = a.value();
    } else if (a.is_flag()) {
      return false;
    } else {
      args.files.push_back(a.arg());
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  const bool folders = !args.gt_root.empty() || !args.res_root.empty() || !args.seqmap.empty();
  if (folders && (args.gt_root.empty() || args.res_root.empty() || !args.files.empty())) {
    return usage_error(command, "--gt-root and --res-root go together, without GT RESULT files");
  }
  if (!folders && (args.files.empty() || args.files.size() % 2 != 0)) {
    return usage_error(command, "give GT RESULT pairs of files, or --gt-root and --res-root");
  }
  try {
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight eval-mot: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
