#pragma once

#include <string>

#include "omninav/core/options.h"  // ClockOptions

namespace omninav::io {

// The state of one stream's clock after reading, worst first from the bottom.
enum class ClockState {
  kInOrder,    // every stamp usable and in order: times are the stamps
  kHeld,       // some stamps a little earlier than the record before: kept in file order
  kRepaired,   // some stamps unusable: replaced from the stream's neighbouring stamps
  kFromOrder,  // the stream's own clock unusable: times from the record order, between the
               // records of the stream named in `reference`
  kRebuilt,    // no stream has a clock: times rebuilt from record order at `rate_hz`
};

// What a reader did with one stream's clock (ODOM, LASER, STEREO or TRUTH).
struct StreamClock {
  std::string stream;
  long count = 0;  // records with a stamp
  ClockState state = ClockState::kInOrder;
  long held = 0;  // stamps kept in file order although earlier than the record before
  double max_backwards_s = 0.0;  // the largest such step
  // Unusable stamps, by kind (one rule each: docs/formats.md).
  long non_finite = 0;     // nan, inf
  long denormal = 0;       // a subnormal double: an uninitialised value written as text
  long negative = 0;       // before 1970
  long wrapped = 0;        // at or beyond 2^32 s: an unsigned 32-bit wrap
  long backwards = 0;      // earlier than the stream's last usable stamp by more than the tolerance
  bool all_equal = false;  // every stamp of the stream the same (and at least three)
  double disagreement_s = 0.0;  // kFromOrder for a usable clock: how far it was off the reference
  double rate_hz = 0.0;         // kRebuilt: the rate used
  std::string reference;        // kFromOrder, kRebuilt: the stream the times follow

  long unusable() const { return non_finite + denormal + negative + wrapped + backwards; }
  // One line for `omninav info` and the build report: "in order", "1816 stamps out of order
  // by at most 6 ms, kept in file order", "all 2008 LASER stamps equal; times rebuilt at
  // 5 Hz from record order", ...
  std::string Describe() const;
};

const char* ClockStateName(ClockState state);

}  // namespace omninav::io
