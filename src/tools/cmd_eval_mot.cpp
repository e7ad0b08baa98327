// `twinsight eval-mot GT RESULT [GT RESULT ...] [--iou T] [--decimals N]`:
// scores MOTChallenge results against ground truth (CLEAR MOT, IDF1, HOTA;
// see metrics/mot_metrics.hpp) and prints the metrics table.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void eval_mot_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: twinsight eval-mot GT RESULT [GT RESULT ...] [--iou T] [--decimals N]\n"
               "  Prints IDF1 IDP IDR Rcll Prcn GT MT PT ML FP FN IDs FM MOTA MOTP HOTA DetA AssA\n"
               "  (py-motmetrics / TrackEval conventions; MOTP = mean 1 - IoU).\n"
               "  MOT16/17 ground truth (9 columns) is preprocessed like the devkit.\n"
               "  --iou T       match threshold on IoU (default 0.5)\n"
               "  --decimals N  digits after the percent point (default 1)\n");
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

}  // namespace

int cmd_eval_mot(int argc, char** argv) {
  std::vector<std::string> files;
  metrics::MotEvalOptions opt;
  int decimals = 1;
  const CommandInfo command{"twinsight eval-mot", eval_mot_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--iou")) {
      opt.iou_threshold = a.real(1e-9, 1.0);  // (0, 1]
    } else if (a.is("--decimals")) {
      decimals = a.integer(0, 8);
    } else if (a.is_flag()) {
      return false;
    } else {
      files.push_back(a.arg());
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (files.empty() || files.size() % 2 != 0) {
    return usage_error(command, "give GT RESULT pairs of files");
  }
  try {
    std::vector<metrics::SequenceReport> reports;
    for (std::size_t k = 0; k < files.size(); k += 2) {
      reports.push_back(metrics::evaluate_sequence(seq_name(files[k]),
                                                   metrics::read_mot_file(files[k]),
                                                   metrics::read_mot_file(files[k + 1]), opt));
    }
    std::fputs(metrics::format_table(reports, decimals).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight eval-mot: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
