// twinsight eval: the paper's Table 1 over sequences, or MOT metrics of two files.
#include <cstdio>
#include <cstring>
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
#include "twinsight/tools/args.hpp"
#include "twinsight/tools/chain_config.hpp"

namespace twinsight::tools {
namespace {

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: twinsight eval --seq DIR [--seq DIR...] [--config FILE] [--frames N]\n"
               "                      [--out DIR] [--json]\n"
               "       twinsight eval --mot GT_FILE RESULT_FILE [--json]\n"
               "Runs the pipeline offline over each sequence (docs/sequence_format.md) and\n"
               "prints the paper's Table 1 (markdown) and MOT metrics; --out writes\n"
               "DIR/<seq>.md, DIR/<seq>.json and the PNG plots DIR/<seq>/error_vs_distance.png,\n"
               "identity_timeline.png and ms_per_frame.png (docs/evaluation.md, Plots).\n"
               "--config takes the processor sections\n"
               "(detector, heading, foot, camera, tracker, identifier, heading_store) of a\n"
               "twinsight YAML file; the sequence's own camera.yaml and poses are used.\n"
               "A recording (docs/recording.md) with gt.csv is scored too: without\n"
               "headings.csv its datagrams.jsonl is decoded (NimbRo reassembler) instead.\n"
               "--mot scores a MOTChallenge result file (twinsight eval-mot); with --json it\n"
               "prints the JSON of metrics/mot_json.hpp instead of the table.\n");
}

int eval_mot(const std::string& gt_path, const std::string& res_path, bool json) {
  try {
    const metrics::MotEvalOptions options;
    const auto report = metrics::evaluate_sequence(
        std::filesystem::path(gt_path).parent_path().filename().string(),
        metrics::read_mot_file(gt_path), metrics::read_mot_file(res_path), options);
    if (json) {
      std::printf("%s\n", metrics::format_mot_json({report}, options).c_str());
    } else {
      std::printf("%s", metrics::format_table({report}, 1).c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight eval: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int cmd_eval(int argc, char** argv) {
  std::vector<std::string> seqs;
  std::string config_path, out_dir;
  int frames = -1;
  bool json = false;
  std::vector<std::string> mot;  // --mot GT RESULT
  const CommandInfo command{"twinsight eval", usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--seq")) {
      seqs.push_back(a.value());
    } else if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--out")) {
      out_dir = a.value();
    } else if (a.is("--frames")) {
      frames = a.integer<int>();
    } else if (a.is("--json")) {
      json = true;
    } else if (a.is("--mot")) {
      mot = {a.value(), a.value()};
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (!mot.empty()) return eval_mot(mot[0], mot[1], json);
  if (seqs.empty()) return usage_error(command, "give --seq DIR or --mot GT RESULT");
  try {
    const ChainConfig chain = load_chain_config(config_path);
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
    for (const std::string& dir : seqs) {
      dataset::Sequence seq = dataset::load_sequence(dir);
      // A recording (docs/recording.md): its heading datagrams instead of headings.csv.
      if (record::load_datagram_headings(dir, seq, chain.reassembly)) {
        std::printf("%s: headings from %s (%zu messages)\n", dir.c_str(), record::kDatagramLogName,
                    seq.headings.size());
      }
      bool labelled = false;
      for (const auto& f : seq.truth) labelled = labelled || !f.empty();
      if (!labelled) {
        throw std::runtime_error(dir +
                                 ": no gt.csv (or no labelled robot): nothing to score "
                                 "(twinsight replay runs it; twinsight label-export labels it)");
      }
      const std::string mismatch =
          eval::team_mismatch(eval::team_of(seq), chain.processor.identifier.robot_ids);
      if (!mismatch.empty()) std::fprintf(stderr, "twinsight eval: %s: %s\n", dir.c_str(), mismatch.c_str());
      eval::RunOptions run;
      run.max_frames = frames;
      const eval::RunResult r =
          eval::run_sequence(seq, chain.processor, chain.heading_store, {}, run);
      const std::string name = std::filesystem::path(dir).filename().string();
      const std::string md = eval::format_markdown(r.table, r.mot);
      const std::string js = eval::format_json(r.table, r.mot);
      std::printf("## %s (%d frames, median %.2f ms per frame)\n\n%s\n", name.c_str(),
                  r.table.frames, r.median_frame_ms(), md.c_str());
      if (json) std::printf("%s\n", js.c_str());
      if (!out_dir.empty()) {
        std::ofstream(out_dir + "/" + name + ".md") << md;
        std::ofstream(out_dir + "/" + name + ".json") << js << "\n";
        std::vector<std::string> written;
        const Status st = eval::write_eval_plots(r, name, out_dir + "/" + name, written);
        if (!st.is_ok()) throw std::runtime_error(st.message);
        const std::string csv = out_dir + "/" + name + "/robot_frames.csv";
        const Status cs = eval::write_robot_frames_csv(r.table, csv);
        if (!cs.is_ok()) throw std::runtime_error(cs.message);
        written.push_back(csv);
        for (const auto& p : written) std::printf("wrote %s\n", p.c_str());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight eval: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace twinsight::tools
