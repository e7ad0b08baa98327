// MOT evaluation reports as JSON, for `twinsight eval-mot --json` and
// `twinsight eval --mot GT RESULT --json`. Built with nlohmann::ordered_json
// (keys in a fixed order, so equal input gives byte-equal output). Pure;
// thread-compatible.
//
// Layout: {"iou_threshold": T, "sequences": [REPORT...], "combined": REPORT},
// where "combined" is combine_reports(sequences) (equal to the one sequence
// when there is one) and REPORT is
//   {"name", "mt_convention": "devkit" | "motmetrics",
//    "idf1", "idp", "idr", "recall", "precision", "mota", "motp",
//    "hota", "deta", "assa", "loca",
//    "counts": {"frames", "gt_dets", "pred_dets", "gt_ids", "tp", "fp", "fn",
//               "idsw", "frag", "mt", "pt", "ml", "idtp", "idfp", "idfn"},
//    "per_alpha": {"alpha", "hota", "deta", "assa", "loca", "tp", "fn", "fp"}}
// Ratios and scores are fractions in [0, 1] (MOTA may be negative), not
// percent; "motp" is the mean 1 - IoU of the matches; "per_alpha" holds arrays
// of kHotaAlphas values, alpha = 0.05 ... 0.95.
#pragma once
#include <string>
#include <vector>

#include "twinsight/metrics/mot_metrics.hpp"

namespace twinsight::metrics {

/// The JSON document above, pretty-printed with two-space indents, no trailing newline.
std::string format_mot_json(const std::vector<SequenceReport>& sequences,
                            const MotEvalOptions& options);

}  // namespace twinsight::metrics
