// twinsight eval: the paper's Table 1 over sequences, or MOT metrics of two files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "twinsight/eval/plots.hpp"
#include "twinsight/eval/robot_frames_csv.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_json.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/record/datagram_log.hpp"
#include "twinsight/tools/chain_config.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

struct EvalArgs {
  std::vector<std::string> seqs;
  std::string config_path, out_dir;
  int frames = -1;
  bool json = false;
  std::vector<std::string> mot;  ///< --mot GT RESULT.
};

/// Lines that are not the figures: on stdout, or on stderr under --json (stdout is the JSON).
std::FILE* notes(const EvalArgs& a) { return a.json ? stderr : stdout; }

int eval_mot(const EvalArgs& a) {
  const metrics::MotEvalOptions options;
  const auto report = metrics::evaluate_sequence(
      std::filesystem::path(a.mot[0]).parent_path().filename().string(),
      metrics::read_mot_file(a.mot[0]), metrics::read_mot_file(a.mot[1]), options);
  if (a.json) {
    std::printf("%s\n", metrics::format_mot_json({report}, options).c_str());
  } else {
    std::printf("%s", metrics::format_table({report}, 1).c_str());
  }
  return 0;
}

/// The sequence of `dir`, with the headings of its datagram log when it is a recording;
/// throws when it has no labelled robot.
dataset::Sequence labelled_sequence(const EvalArgs& a, const std::string& dir,
                                    const ChainConfig& chain) {
  dataset::Sequence seq = dataset::load_sequence(dir);
  // A recording (docs/recording.md): its heading datagrams instead of headings.csv.
  if (record::load_datagram_headings(dir, seq, chain.reassembly)) {
    std::fprintf(notes(a), "%s: headings from %s (%zu messages)\n", dir.c_str(),
                 record::kDatagramLogName, seq.headings.size());
  }
  bool labelled = false;
  for (const auto& f : seq.truth) labelled = labelled || !f.empty();
  if (!labelled) {
    throw std::runtime_error(dir +
                             ": no gt.csv (or no labelled robot): nothing to score "
                             "(twinsight replay runs it; twinsight label-export labels it)");
  }
  return seq;
}

/// --out: DIR/<name>.md, .json, the plots and robot_frames.csv.
void write_outputs(const EvalArgs& a, const std::string& name, const eval::RunResult& r,
                   const std::string& md, const std::string& js) {
  std::ofstream(a.out_dir + "/" + name + ".md") << md;
  std::ofstream(a.out_dir + "/" + name + ".json") << js << "\n";
  std::vector<std::string> written;
  const Status st = eval::write_eval_plots(r, name, a.out_dir + "/" + name, written);
  if (!st.is_ok()) throw std::runtime_error(st.message);
  const std::string csv = a.out_dir + "/" + name + "/robot_frames.csv";
  const Status cs = eval::write_robot_frames_csv(r.table, csv);
  if (!cs.is_ok()) throw std::runtime_error(cs.message);
  written.push_back(csv);
  for (const auto& p : written) std::fprintf(notes(a), "wrote %s\n", p.c_str());
}

/// One sequence scored: its table printed (text), its JSON returned.
nlohmann::ordered_json eval_sequence(const EvalArgs& a, const std::string& dir,
                                     const ChainConfig& chain) {
  const dataset::Sequence seq = labelled_sequence(a, dir, chain);
  const std::string mismatch =
      eval::team_mismatch(eval::team_of(seq), chain.processor.identifier.robot_ids);
  if (!mismatch.empty()) std::fprintf(stderr, "twinsight eval: %s: %s\n", dir.c_str(), mismatch.c_str());
  eval::RunOptions run;
  run.max_frames = a.frames;
  const eval::RunResult r = eval::run_sequence(seq, chain.processor, chain.heading_store, {}, run);
  const std::string name = std::filesystem::path(dir).filename().string();
  const std::string md = eval::format_markdown(r.table, r.mot);
  const std::string js = eval::format_json(r.table, r.mot);
  if (!a.json) {
    std::printf("## %s (%d frames, median %.2f ms per frame)\n\n%s\n", name.c_str(),
                r.table.frames, r.median_frame_ms(), md.c_str());
  }
  if (!a.out_dir.empty()) write_outputs(a, name, r, md, js);
  // eval::format_json's text; a figure it writes as nan (no JSON number) leaves it a string.
  nlohmann::ordered_json table1 = nlohmann::ordered_json::parse(js, nullptr, false);
  if (table1.is_discarded()) table1 = js;
  return {{"name", name},
          {"frames", r.table.frames},
          {"median_ms_per_frame", r.median_frame_ms()},
          {"table1", table1}};
}

int eval_sequences(const EvalArgs& a) {
  const ChainConfig chain = load_chain_config(a.config_path);
  if (!a.out_dir.empty()) std::filesystem::create_directories(a.out_dir);
  nlohmann::ordered_json sequences = nlohmann::ordered_json::array();
  for (const std::string& dir : a.seqs) sequences.push_back(eval_sequence(a, dir, chain));
  if (a.json) print_json({{"sequences", sequences}});
  return 0;
}

}  // namespace

int cmd_eval(int argc, char** argv) {
  Command app{
      "Runs the pipeline offline over each sequence (docs/sequence_format.md) and\n"
      "prints the paper's Table 1 (markdown) and MOT metrics; --out writes\n"
      "DIR/<seq>.md, DIR/<seq>.json and the PNG plots DIR/<seq>/error_vs_distance.png,\n"
      "identity_timeline.png and ms_per_frame.png (docs/evaluation.md, Plots).\n"
      "The sequence's own camera.yaml and poses are used. A recording (docs/recording.md)\n"
      "with gt.csv is scored too: without headings.csv its datagrams.jsonl is decoded\n"
      "(NimbRo reassembler) instead.\n"
      "--mot scores a MOTChallenge result file (twinsight eval-mot).",
      "twinsight eval"};
  EvalArgs a;
  app.add_option("--seq", a.seqs, "sequence folders")->type_name("DIR")->allow_extra_args(false);
  add_config_option(app, a.config_path,
                    "the processor sections (detector, heading, foot, camera, tracker, "
                    "identifier) and heading_store");
  app.add_option("--frames", a.frames, "score the first N frames of each (-1: all)");
  app.add_option("--out", a.out_dir, "report folder")->type_name("DIR");
  app.add_flag("--json", a.json,
               "print one JSON document (the Table 1 of each sequence, or the MOT metrics of "
               "metrics/mot_json.hpp) instead of the tables");
  app.add_option("--mot", a.mot, "score a MOTChallenge result file")
      ->expected(2)
      ->type_name("GT_FILE RESULT_FILE");
  if (const auto rc = app.read(argc, argv)) return *rc;
  if (a.mot.empty() && a.seqs.empty()) return app.usage_error("give --seq DIR or --mot GT RESULT");
  return app.run(2, [&] { return a.mot.empty() ? eval_sequences(a) : eval_mot(a); });
}

}  // namespace twinsight::tools
