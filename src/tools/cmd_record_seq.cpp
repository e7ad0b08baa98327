// twinsight record-seq: the recording twinsightd would have made of a sequence.
#include <cstdio>
#include <string>

#include "twinsight/replay/sequence_recording.hpp"

namespace twinsight::tools {

int cmd_record_seq(int argc, char** argv) {
  std::string seq, out;
  replay::SequenceRecordingOptions opt;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--seq") {
        seq = next();
      } else if (a == "--out") {
        out = next();
      } else if (a == "--max-size-mb") {
        opt.recording.max_size_mb = std::stod(next());
      } else if (a == "--no-labels") {
        opt.copy_labels = false;
      } else if (a == "--help" || a == "-h") {
        std::printf(
            "usage: twinsight record-seq --seq SEQ_DIR --out REC_DIR [--max-size-mb MB] "
            "[--no-labels]\n"
            "Writes the recording twinsightd would make of a sequence (docs/recording.md):\n"
            "frames through the recorder, headings.csv as the NimbRo datagrams the robots\n"
            "send (datagrams.jsonl), gt.csv as labels (unless --no-labels).\n");
        return 0;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
    if (seq.empty() || out.empty()) throw std::invalid_argument("--seq and --out are required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight record-seq: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    const replay::SequenceRecordingResult r = replay::record_sequence(seq, out, opt);
    std::printf("%s: %d frames, %d messages as %d datagrams; recorder %s: %llu frames, %llu "
                "datagrams, %.1f MB\n",
                out.c_str(), r.frames, r.messages, r.datagrams, record::to_string(r.state),
                static_cast<unsigned long long>(r.counters.frames_written),
                static_cast<unsigned long long>(r.counters.datagrams_written),
                static_cast<double>(r.counters.bytes_written) / (1024.0 * 1024.0));
    return r.state == record::RecorderState::kFailed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight record-seq: %s\n", e.what());
    return 2;
  }
}

}  // namespace twinsight::tools
