// twinsight record-seq: the recording twinsightd would have made of a sequence.
#include <cstdio>
#include <string>

#include "twinsight/replay/sequence_recording.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {

namespace {

void record_seq_usage(std::FILE* out) {
  std::fprintf(out,
      "usage: twinsight record-seq --seq SEQ_DIR --out REC_DIR [--max-size-mb MB] "
      "[--no-labels]\n"
      "Writes the recording twinsightd would make of a sequence (docs/recording.md):\n"
      "frames through the recorder, headings.csv as the NimbRo datagrams the robots\n"
      "send (datagrams.jsonl), gt.csv as labels (unless --no-labels).\n");
}

}  // namespace

int cmd_record_seq(int argc, char** argv) {
  std::string seq, out;
  replay::SequenceRecordingOptions opt;
  const CommandInfo command{"twinsight record-seq", record_seq_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--seq")) {
      seq = a.value();
    } else if (a.is("--out")) {
      out = a.value();
    } else if (a.is("--max-size-mb")) {
      opt.recording.max_size_mb = a.real(1.0, 1e7);  // recording.max_size_mb's range
    } else if (a.is("--no-labels")) {
      opt.copy_labels = false;
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (seq.empty() || out.empty()) return usage_error(command, "--seq and --out are required");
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
