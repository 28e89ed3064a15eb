#include "omninav/io/live_input.h"

#include <sstream>
#include <vector>

#include "omninav/core/errors.h"
#include "omninav/io/disparity_png.h"
#include "record_clock.h"
#include "record_line.h"
#include "tokenize.h"

namespace omninav::io {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int Sextet(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

}  // namespace

std::optional<std::string> DecodeBase64(const std::string& text) {
  if (text.size() % 4 != 0) return std::nullopt;
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        v[k] = 0;
        ++pad;
      } else if (pad > 0 || (v[k] = Sextet(c)) < 0) {
        return std::nullopt;
      }
    }
    const unsigned n = (v[0] << 18) | (v[1] << 12) | (v[2] << 6) | v[3];
    out.push_back(static_cast<char>((n >> 16) & 0xff));
    if (pad < 2) out.push_back(static_cast<char>((n >> 8) & 0xff));
    if (pad < 1) out.push_back(static_cast<char>(n & 0xff));
  }
  return out;
}

std::string EncodeBase64(const std::string& bytes) {
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    unsigned v = 0;
    for (size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (size_t k = 0; k < 4; ++k) {
      out.push_back(k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=');
    }
  }
  return out;
}

LiveInput::LiveInput(std::istream& in, const SensorConfig& sensors, std::string base_dir,
                     std::string name, const ClockOptions& clock)
    : in_(in),
      sensors_(sensors),
      base_dir_(std::move(base_dir)),
      name_(std::move(name)),
      clock_(std::make_unique<RecordClock>(clock)) {}

LiveInput::~LiveInput() = default;

std::optional<Record> LiveInput::Next() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    try {
      Record r;
      const std::vector<std::string_view> f = SplitFields(line);
      // Matching a pair takes 20-30 ms, more than a live cycle has: the live input takes the
      // disparity images a rig's own matcher gives.
      if (!f.empty() && f[0] == "STEREO_PAIR") {
        throw BadRecord{"STEREO_PAIR: the live input takes disparity images (STEREO), not pairs"};
      }
      if (f.size() == 3 && f[0] == "STEREO" && f[2].substr(0, 7) == "base64:") {
        if (!sensors_.has_stereo) throw BadRecord{"STEREO record but the sensors have no stereo"};
        const auto png = DecodeBase64(std::string(f[2].substr(7)));
        if (!png) throw BadRecord{"STEREO: the inline PNG is not valid base64"};
        StereoRecord st;
        st.time_s = FieldNumber(f[1], "time", false);
        st.path = "inline";
        st.disparity =
            DecodeDisparityPng(std::vector<uint8_t>(png->begin(), png->end()), "inline PNG",
                               sensors_.stereo.width, sensors_.stereo.height);
        r = std::move(st);
      } else {
        r = ParseRecordLine(line, sensors_, base_dir_, true);
      }
      SetRecordTime(&r, clock_->Time(line_, static_cast<int>(r.index()), RecordTime(r)));
      return r;
    } catch (const BadRecord& bad) {
      throw InputError(name_, line_, bad.what);
    } catch (const InputError& e) {
      throw InputError(name_, line_, std::string("STEREO: ") + e.what());
    } catch (const IoError& e) {
      throw InputError(name_, line_, std::string("STEREO: ") + e.what());
    }
  }
  return std::nullopt;
}

}  // namespace omninav::io
