#include "twinsight/metrics/mot_json.hpp"

#include <nlohmann/json.hpp>

namespace twinsight::metrics {
namespace {

using Json = nlohmann::ordered_json;

Json counts_json(const MotCounts& c) {
  Json j;
  j["frames"] = c.num_frames;
  j["gt_dets"] = c.num_objects;
  j["pred_dets"] = c.num_predictions;
  j["gt_ids"] = c.num_unique_objects;
  j["tp"] = c.num_matches;
  j["fp"] = c.num_false_positives;
  j["fn"] = c.num_misses;
  j["idsw"] = c.num_switches;
  j["frag"] = c.num_fragmentations;
  j["mt"] = c.mostly_tracked;
  j["pt"] = c.partially_tracked;
  j["ml"] = c.mostly_lost;
  j["idtp"] = c.idtp;
  j["idfp"] = c.idfp;
  j["idfn"] = c.idfn;
  return j;
}

Json per_alpha_json(const HotaResult& h) {
  Json alpha = Json::array();
  for (int a = 0; a < kHotaAlphas; ++a) alpha.push_back(alpha_value(a));
  Json j;
  j["alpha"] = alpha;
  j["hota"] = h.hota_alpha;
  j["deta"] = h.deta_alpha;
  j["assa"] = h.assa_alpha;
  j["loca"] = h.loca_alpha;
  j["tp"] = h.tp_alpha;
  j["fn"] = h.fn_alpha;
  j["fp"] = h.fp_alpha;
  return j;
}

Json report_json(const SequenceReport& r) {
  const MotSummary& s = r.mot;
  Json j;
  j["name"] = r.name;
  j["mt_convention"] = to_string(r.mt_convention);
  j["idf1"] = s.idf1;
  j["idp"] = s.idp;
  j["idr"] = s.idr;
  j["recall"] = s.recall;
  j["precision"] = s.precision;
  j["mota"] = s.mota;
  j["motp"] = s.motp;
  j["hota"] = r.hota.hota;
  j["deta"] = r.hota.deta;
  j["assa"] = r.hota.assa;
  j["loca"] = r.hota.loca;
  j["counts"] = counts_json(s.counts);
  j["per_alpha"] = per_alpha_json(r.hota);
  return j;
}

}  // namespace

std::string format_mot_json(const std::vector<SequenceReport>& sequences,
                            const MotEvalOptions& options) {
  Json doc;
  doc["iou_threshold"] = options.iou_threshold;
  Json seqs = Json::array();
  for (const SequenceReport& r : sequences) seqs.push_back(report_json(r));
  doc["sequences"] = std::move(seqs);
  doc["combined"] = report_json(combine_reports(sequences));
  return doc.dump(2);
}

}  // namespace twinsight::metrics
