#include "twinsight/io/seq_gaps.hpp"

namespace twinsight::io {

SeqObservation SeqGapCounter::observe(std::uint64_t seq) {
  SeqObservation o;
  if (!previous_) {
    o.step = SeqStep::kFirst;
  } else if (seq > *previous_) {
    o.step = SeqStep::kForward;
    o.gaps = seq - *previous_ - 1;
  } else {
    o.step = SeqStep::kRestart;
  }
  previous_ = seq;
  return o;
}

}  // namespace twinsight::io
