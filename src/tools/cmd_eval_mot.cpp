// `twinsight eval-mot GT RESULT [GT RESULT ...] [--iou T] [--decimals N]`:
// scores MOTChallenge results against ground truth (CLEAR MOT, IDF1, HOTA;
// see metrics/mot_metrics.hpp) and prints the metrics table.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "twinsight/metrics/mot_metrics.hpp"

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
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      eval_mot_usage(stdout);
      return 0;
    }
    if (a == "--iou" || a == "--decimals") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "twinsight eval-mot: %s needs a value\n", a.c_str());
        return 2;
      }
      const double v = std::atof(argv[++i]);
      if (a == "--iou") {
        if (!(v > 0.0 && v <= 1.0)) {
          std::fprintf(stderr, "twinsight eval-mot: --iou must be in (0, 1]\n");
          return 2;
        }
        opt.iou_threshold = v;
      } else {
        decimals = static_cast<int>(v);
        if (decimals < 0 || decimals > 8) decimals = 1;
      }
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "twinsight eval-mot: unknown option '%s'\n", a.c_str());
      eval_mot_usage(stderr);
      return 2;
    }
    files.push_back(a);
  }
  if (files.empty() || files.size() % 2 != 0) {
    eval_mot_usage(stderr);
    return 2;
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
