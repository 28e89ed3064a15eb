#include "record_clock.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "omninav/core/statistics.h"
#include "tokenize.h"

namespace omninav::io {
namespace {

const char* const kStreamNames[kStreamCount] = {"ODOM", "LASER", "STEREO", "TRUTH"};

// 2^32 s less two days: a stamp this late is an unsigned 32-bit counter that wrapped (or
// -1 stored in one), not a date.
constexpr double kWrappedStampS = 4294967296.0 - 2 * 86400.0;

std::string Printf(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}

std::string Duration(double s) {
  return s < 1.0 ? Printf("%.3g ms", 1000.0 * s) : Printf("%.3g s", s);
}

// The records of one stream and what the planner made of them.
struct StreamWork {
  std::vector<size_t> entries;  // indices into the entries, in file order
  std::vector<char> usable;     // per record: its stamp is a time
  long usable_count = 0;
  bool keeps_clock() const {
    return usable_count >= 2 || (usable_count >= 1 && usable_count == long(entries.size()));
  }
};

// Marks each stamp of the stream usable or counts it as unusable by kind.
void ClassifyStamps(const std::vector<StampEntry>& entries, double tolerance_s, StreamWork* w,
                    StreamClock* clock) {
  const size_t n = w->entries.size();
  w->usable.assign(n, 0);
  bool equal = n >= 3;
  for (size_t k = 1; k < n && equal; ++k) {
    equal = entries[w->entries[k]].stamp == entries[w->entries[0]].stamp;
  }
  if (equal) {
    clock->all_equal = true;
    return;
  }
  double last = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < n; ++k) {
    const double s = entries[w->entries[k]].stamp;
    if (!std::isfinite(s)) {
      ++clock->non_finite;
    } else if (std::fpclassify(s) == FP_SUBNORMAL) {
      ++clock->denormal;
    } else if (s < 0.0) {
      ++clock->negative;
    } else if (s >= kWrappedStampS) {
      ++clock->wrapped;
    } else if (s < last - tolerance_s) {
      ++clock->backwards;
    } else {
      w->usable[k] = 1;
      ++w->usable_count;
      last = std::max(last, s);
    }
  }
}

// Replaces the stream's unusable stamps: linear in the record index between the usable
// stamps around them, and at the ends from the median interval between usable stamps.
void FillFromNeighbours(const std::vector<StampEntry>& entries, const StreamWork& w,
                        std::vector<double>* times) {
  const size_t n = w.entries.size();
  std::vector<size_t> good;
  for (size_t k = 0; k < n; ++k) {
    if (w.usable[k]) good.push_back(k);
  }
  std::vector<double> steps;
  for (size_t g = 1; g < good.size(); ++g) {
    steps.push_back((entries[w.entries[good[g]]].stamp - entries[w.entries[good[g - 1]]].stamp) /
                    double(good[g] - good[g - 1]));
  }
  const double step = steps.empty() ? 0.0 : std::max(0.0, Percentile(steps, 0.5));
  size_t next = 0;  // the first usable record at or after k
  for (size_t k = 0; k < n; ++k) {
    while (next < good.size() && good[next] < k) ++next;
    double t = 0.0;
    if (next < good.size() && good[next] == k) {
      t = entries[w.entries[k]].stamp;
    } else if (next == 0) {
      t = entries[w.entries[good[0]]].stamp - double(good[0] - k) * step;
    } else if (next == good.size()) {
      t = entries[w.entries[good.back()]].stamp + double(k - good.back()) * step;
    } else {
      const size_t a = good[next - 1], b = good[next];
      const double ta = entries[w.entries[a]].stamp, tb = entries[w.entries[b]].stamp;
      t = ta + (tb - ta) * double(k - a) / double(b - a);
    }
    (*times)[w.entries[k]] = t;
  }
}

// The time of a record on `line` from the record order: linear in the line number between
// the reference stream's records around it (beyond its ends, at its first/last slope).
class OrderClock {
 public:
  OrderClock(const std::vector<StampEntry>& entries, const std::vector<double>& times,
             const StreamWork& reference) {
    for (size_t i : reference.entries) {
      lines_.push_back(entries[i].line);
      times_.push_back(times[i]);
    }
  }
  double TimeAt(int line) const {
    const size_t n = lines_.size();
    if (n == 1) return times_[0];
    const size_t j = std::upper_bound(lines_.begin(), lines_.end(), line) - lines_.begin();
    const size_t a = j == 0 ? 0 : (j == n ? n - 2 : j - 1);
    const double slope = (times_[a + 1] - times_[a]) / double(lines_[a + 1] - lines_[a]);
    return times_[a] + slope * double(line - lines_[a]);
  }
  // The reference's times before and after `line` (-inf / +inf beyond its ends).
  std::pair<double, double> Bracket(int line) const {
    const double inf = std::numeric_limits<double>::infinity();
    const size_t j = std::upper_bound(lines_.begin(), lines_.end(), line) - lines_.begin();
    return {j == 0 ? -inf : times_[j - 1], j == lines_.size() ? inf : times_[j]};
  }

 private:
  std::vector<int> lines_;
  std::vector<double> times_;
};

void PlaceFromOrder(const std::vector<StampEntry>& entries, const OrderClock& order,
                    const StreamWork& w, std::vector<double>* times) {
  for (size_t i : w.entries) (*times)[i] = order.TimeAt(entries[i].line);
}

// How far the stream's times lie outside the reference's around them, beyond the tolerance
// (0 when they agree).
double Disagreement(const std::vector<StampEntry>& entries, const std::vector<double>& times,
                    const OrderClock& order, const StreamWork& w, double tolerance_s) {
  double worst = 0.0;
  for (size_t i : w.entries) {
    const auto [before, after] = order.Bracket(entries[i].line);
    worst = std::max({worst, before - tolerance_s - times[i], times[i] - after - tolerance_s});
  }
  return worst > 0.0 ? worst + tolerance_s : 0.0;
}

}  // namespace

bool IsUsableStamp(double stamp) {
  return std::isfinite(stamp) && std::fpclassify(stamp) != FP_SUBNORMAL && stamp >= 0.0 &&
         stamp < kWrappedStampS;
}

const char* ClockStateName(ClockState state) {
  switch (state) {
    case ClockState::kInOrder:
      return "in_order";
    case ClockState::kHeld:
      return "held";
    case ClockState::kRepaired:
      return "repaired";
    case ClockState::kFromOrder:
      return "from_order";
    case ClockState::kRebuilt:
      return "rebuilt";
  }
  return "?";
}

std::string StreamClock::Describe() const {
  std::vector<std::string> parts;
  if (all_equal) {
    parts.push_back("all " + std::to_string(count) + " " + stream + " stamps equal");
  } else if (unusable() > 0) {
    std::string kinds;
    auto kind = [&](long n, const char* name) {
      if (n == 0) return;
      kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " + name;
    };
    kind(non_finite, "not finite");
    kind(denormal, "denormal");
    kind(negative, "negative");
    kind(wrapped, "wrapped at 2^32 s");
    kind(backwards, "earlier than the stream before them");
    parts.push_back(std::to_string(unusable()) + (unusable() == 1 ? " stamp" : " stamps") +
                    " unusable (" + kinds + ")");
  }
  if (state == ClockState::kRepaired) {
    parts.push_back("replaced from the neighbouring stamps of the stream");
  } else if (state == ClockState::kFromOrder) {
    if (disagreement_s > 0.0) {
      parts.push_back("clock off " + reference + "'s by up to " + Duration(disagreement_s));
    }
    parts.push_back("times from record order between " + reference + " records");
  } else if (state == ClockState::kRebuilt) {
    parts.push_back(Printf("times rebuilt at %g Hz from record order", rate_hz));
  }
  if (held > 0) {
    parts.push_back(std::to_string(held) + (held == 1 ? " stamp" : " stamps") +
                    " out of order by at most " + Duration(max_backwards_s) +
                    ", kept in file order");
  }
  if (parts.empty()) return "in order";
  std::string out = parts[0];
  for (size_t i = 1; i < parts.size(); ++i) out += "; " + parts[i];
  return out;
}

RecordClock::RecordClock(const ClockOptions& options) : options_(options) {
  for (int s = 0; s < kStreamCount; ++s) clocks_[s].stream = kStreamNames[s];
}

void RecordClock::Plan(const std::vector<StampEntry>& entries) {
  planned_ = true;
  lines_.clear();
  times_.clear();
  cursor_ = 0;
  if (entries.empty()) return;
  const double tol = options_.backwards_tolerance_s;
  StreamWork work[kStreamCount];
  for (size_t i = 0; i < entries.size(); ++i) work[entries[i].stream].entries.push_back(i);
  std::vector<double> times(entries.size(), 0.0);

  // 1. Each stream's own stamps: usable ones stay, unusable ones come from their neighbours.
  int reference = -1;
  for (int s = 0; s < kStreamCount; ++s) {
    StreamClock& c = clocks_[s];
    c = StreamClock{};
    c.stream = kStreamNames[s];
    c.count = long(work[s].entries.size());
    if (c.count == 0) continue;
    ClassifyStamps(entries, tol, &work[s], &c);
    if (!work[s].keeps_clock()) continue;
    FillFromNeighbours(entries, work[s], &times);
    if (c.unusable() > 0) c.state = ClockState::kRepaired;
    if (work[s].usable_count < 2) continue;
    // The reference clock: the LRF's when it has one, else the stream with most stamps.
    if (reference < 0 || s == kLaserStream ||
        (reference != kLaserStream && work[s].usable_count > work[reference].usable_count)) {
      reference = s;
    }
  }

  // 2. No stream has a clock: rebuild the LRF's (else the longest stream's) from record order.
  const bool rebuilt = reference < 0;
  if (rebuilt) {
    reference = kLaserStream;
    if (work[kLaserStream].entries.empty()) {
      for (int s = 0; s < kStreamCount; ++s) {
        if (work[s].entries.size() > work[reference].entries.size()) reference = s;
      }
    }
    const StreamWork& w = work[reference];
    const double first = entries[w.entries[0]].stamp;
    const double t0 = IsUsableStamp(first) ? first : 0.0;
    for (size_t k = 0; k < w.entries.size(); ++k) {
      times[w.entries[k]] = t0 + double(k) / options_.nominal_rate_hz;
    }
    clocks_[reference].state = ClockState::kRebuilt;
    clocks_[reference].rate_hz = options_.nominal_rate_hz;
  }

  // 3. The other streams: a stream without a clock of its own, or whose clock disagrees
  //    with the reference's beyond the tolerance, takes its times from the record order.
  const OrderClock order(entries, times, work[reference]);
  for (int s = 0; s < kStreamCount; ++s) {
    if (s == reference || work[s].entries.empty()) continue;
    StreamClock& c = clocks_[s];
    if (!rebuilt && work[s].keeps_clock()) {
      c.disagreement_s = Disagreement(entries, times, order, work[s], tol);
      if (c.disagreement_s == 0.0) continue;
    }
    PlaceFromOrder(entries, order, work[s], &times);
    c.state = ClockState::kFromOrder;
    c.reference = kStreamNames[reference];
  }

  // 4. File order is the order: a time a little earlier than the one before is held at it.
  double last = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < entries.size(); ++i) {
    if (times[i] < last) {
      StreamClock& c = clocks_[entries[i].stream];
      ++c.held;
      c.max_backwards_s = std::max(c.max_backwards_s, last - times[i]);
      if (c.state == ClockState::kInOrder) c.state = ClockState::kHeld;
      times[i] = last;
    }
    last = times[i];
  }

  times_ = std::move(times);
  for (const StampEntry& e : entries) lines_.push_back(e.line);
}

double RecordClock::Time(int line, int stream, double stamp) {
  if (!planned_) return StreamingTime(stream, stamp);
  while (cursor_ < lines_.size() && lines_[cursor_] < line) ++cursor_;
  if (cursor_ < lines_.size() && lines_[cursor_] == line) return times_[cursor_];
  return StreamingTime(stream, stamp);  // not seen by the first pass: cannot happen
}

double RecordClock::StreamingTime(int stream, double stamp) {
  if (!IsUsableStamp(stamp)) {
    throw BadRecord{"time " + Printf("%.10g", stamp) +
                    " is unusable (not finite, denormal, negative or wrapped) and this input "
                    "is read once, so the clock cannot be repaired"};
  }
  const double tol = options_.backwards_tolerance_s;
  if (stamp < last_time_s_ - tol) {
    throw BadRecord{"time " + Printf("%.10g", stamp) + " goes backwards by " +
                    Duration(last_time_s_ - stamp) + " (more than the tolerance of " +
                    Duration(tol) + ")"};
  }
  StreamClock& c = clocks_[stream];
  ++c.count;
  if (stamp < last_time_s_) {
    ++c.held;
    c.max_backwards_s = std::max(c.max_backwards_s, last_time_s_ - stamp);
    c.state = std::max(c.state, ClockState::kHeld);
    stamp = last_time_s_;
  }
  last_time_s_ = stamp;
  return stamp;
}

std::vector<StreamClock> RecordClock::streams() const {
  std::vector<StreamClock> out;
  for (const StreamClock& c : clocks_) {
    if (c.count > 0) out.push_back(c);
  }
  return out;
}

}  // namespace omninav::io
