// twinsight record-seq: the recording twinsightd would have made of a sequence.
#include <cstdio>
#include <string>

#include "twinsight/replay/sequence_recording.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {

int cmd_record_seq(int argc, char** argv) {
  Command app{
      "Writes the recording twinsightd would make of a sequence (docs/recording.md):\n"
      "frames through the recorder, headings.csv as the NimbRo datagrams the robots\n"
      "send (datagrams.jsonl), gt.csv as labels (unless --no-labels).",
      "twinsight record-seq"};
  std::string seq, out;
  replay::SequenceRecordingOptions opt;
  bool no_labels = false;
  app.add_option("--seq", seq, "sequence folder")->required()->type_name("SEQ_DIR");
  app.add_option("--out", out, "recording folder to write")->required()->type_name("REC_DIR");
  app.add_option("--max-size-mb", opt.recording.max_size_mb, "recording size bound (MB)")
      ->check(CLI::Range(1.0, 1e7));  // recording.max_size_mb's range
  app.add_flag("--no-labels", no_labels, "do not copy gt.csv");
  if (const auto rc = app.read(argc, argv)) return *rc;
  opt.copy_labels = !no_labels;
  return app.run(2, [&] {
    const replay::SequenceRecordingResult r = replay::record_sequence(seq, out, opt);
    std::printf("%s: %d frames, %d messages as %d datagrams; recorder %s: %llu frames, %llu "
                "datagrams, %.1f MB\n",
                out.c_str(), r.frames, r.messages, r.datagrams, record::to_string(r.state),
                static_cast<unsigned long long>(r.counters.frames_written),
                static_cast<unsigned long long>(r.counters.datagrams_written),
                static_cast<double>(r.counters.bytes_written) / (1024.0 * 1024.0));
    return r.state == record::RecorderState::kFailed ? 1 : 0;
  });
}

}  // namespace twinsight::tools
