#include "anim/frames.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <set>

namespace rm::anim {
namespace {

int number(const std::string& item, const std::string& text, const std::string& spec) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || text[0] == '+' ||
      text[0] == '-')
    throw FrameSpecError("--frames " + spec + ": '" + item +
                         "' is not a frame, a range A-B or A-B:STEP (frames are whole numbers "
                         "from 0)");
  return v;
}

// One %[0][width]d conversion at pattern[i] ('%'): its end, or npos when it is something else.
size_t conversionEnd(const std::string& p, size_t i) {
  size_t j = i + 1;
  if (j < p.size() && p[j] == '0') ++j;
  size_t digits = 0;
  while (j < p.size() && std::isdigit(static_cast<unsigned char>(p[j])) && digits < 2)
    ++j, ++digits;
  if (j < p.size() && p[j] == 'd') return j + 1;
  return std::string::npos;
}

}  // namespace

std::vector<int> parseFrameSpec(const std::string& spec, int count) {
  std::vector<int> out;
  std::set<int> seen;
  auto add = [&](int f, const std::string& item) {
    if (f >= count)
      throw FrameSpecError("--frames " + spec + ": frame " + std::to_string(f) + " (in '" + item +
                           "') is past the animation's last frame, " + std::to_string(count - 1));
    if (!seen.insert(f).second)
      throw FrameSpecError("--frames " + spec + ": frame " + std::to_string(f) +
                           " is listed twice");
    out.push_back(f);
  };
  if (spec.empty()) throw FrameSpecError("--frames: expected frames, e.g. 0-99, 0-99:5 or 1,5,9");
  size_t start = 0;
  while (start <= spec.size()) {
    size_t comma = spec.find(',', start);
    if (comma == std::string::npos) comma = spec.size();
    const std::string item = spec.substr(start, comma - start);
    if (item == "all") {
      for (int f = 0; f < count; ++f) add(f, item);
    } else {
      const size_t colon = item.find(':');
      const std::string range = item.substr(0, colon);
      int step = 1;
      if (colon != std::string::npos) {
        step = number(item, item.substr(colon + 1), spec);
        if (step < 1)
          throw FrameSpecError("--frames " + spec + ": the step in '" + item +
                               "' must be at least 1");
      }
      const size_t dash = range.find('-', 1);
      if (dash == std::string::npos) {
        if (colon != std::string::npos)
          throw FrameSpecError("--frames " + spec + ": '" + item +
                               "': a step needs a range, A-B:STEP");
        add(number(item, range, spec), item);
      } else {
        const int a = number(item, range.substr(0, dash), spec);
        const int b = number(item, range.substr(dash + 1), spec);
        if (b < a)
          throw FrameSpecError("--frames " + spec + ": the range '" + item +
                               "' ends before it starts");
        for (long f = a; f <= b; f += step) add(static_cast<int>(f), item);
      }
    }
    if (comma == spec.size()) break;
    start = comma + 1;
  }
  return out;
}

bool isChunkSpec(const std::string& spec) { return spec.rfind("chunk:", 0) == 0; }

int parseChunkSize(const std::string& spec) {
  const std::string text = spec.substr(spec.find(':') + 1);
  int k = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), k);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || text[0] == '+' ||
      text[0] == '-' || k < 1)
    throw FrameSpecError("--frames " + spec +
                         ": expected chunk:K, K the number of frames of a chunk (a whole number "
                         "from 1), e.g. chunk:10");
  return k;
}

std::optional<int> parseChunkIndex(const std::string& text) {
  int i = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), i);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || text[0] == '+' ||
      text[0] == '-')
    return std::nullopt;
  return i;
}

int chunkIndexFromOption(const std::string& text) {
  const std::optional<int> i = parseChunkIndex(text);
  if (!i)
    throw FrameSpecError("--chunk " + text +
                         ": expected a chunk number, a whole number from 0 (chunk 0 is the "
                         "first frames)");
  return *i;
}

int chunkIndexFromSlurm(const std::string& spec, const char* taskId) {
  if (!taskId)
    throw FrameSpecError("--frames " + spec +
                         ": SLURM_ARRAY_TASK_ID is not set; it names the chunk in a task of a "
                         "Slurm job array (sbatch --array=0-N); elsewhere give the chunk with "
                         "--chunk I");
  const std::optional<int> i = parseChunkIndex(taskId);
  if (!i)
    throw FrameSpecError("--frames " + spec + ": SLURM_ARRAY_TASK_ID is '" + taskId +
                         "', not a chunk number (a whole number from 0)");
  return *i;
}

int chunkCount(int size, int count) {
  return count <= 0 ? 0 : static_cast<int>((static_cast<int64_t>(count) + size - 1) / size);
}

std::vector<int> chunkFrames(int index, int size, int count) {
  const int64_t first = static_cast<int64_t>(index) * size;
  const int64_t end = std::min<int64_t>(first + size, count);
  std::vector<int> out;
  for (int64_t f = first; f < end; ++f) out.push_back(static_cast<int>(f));
  return out;
}

bool hasFramePattern(const std::string& p) {
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') continue;
    if (i + 1 < p.size() && p[i + 1] == '%') {
      ++i;
      continue;
    }
    if (conversionEnd(p, i) != std::string::npos) return true;
  }
  return false;
}

void checkFramePattern(const std::string& p) {
  int conversions = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') continue;
    if (i + 1 < p.size() && p[i + 1] == '%') {
      ++i;
      continue;
    }
    const size_t end = conversionEnd(p, i);
    if (end == std::string::npos)
      throw FrameSpecError("-o " + p + ": '%" + p.substr(i + 1, 3) +
                           "...' is not a frame number; write %d, %4d or %04d (and %% for a "
                           "percent sign)");
    ++conversions;
    i = end - 1;
  }
  if (conversions != 1)
    throw FrameSpecError("-o " + p +
                         (conversions == 0
                              ? ": several frames need a file name pattern with the frame number, "
                                "e.g. frames/bulb_%04d.png"
                              : ": the file name pattern has more than one frame number"));
}

std::string framePath(const std::string& p, int frame) {
  std::string out;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') {
      out += p[i];
      continue;
    }
    if (i + 1 < p.size() && p[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    const size_t end = conversionEnd(p, i);
    if (end == std::string::npos) {
      out += p[i];
      continue;
    }
    // %[0][width]d by hand (frames are never negative).
    const bool zero = p[i + 1] == '0';
    const std::string widthText =
        p.substr(i + 1 + (zero ? 1 : 0), end - 1 - (i + 1 + (zero ? 1 : 0)));
    const size_t width = widthText.empty() ? 0 : static_cast<size_t>(std::stoi(widthText));
    const std::string digits = std::to_string(frame);
    if (digits.size() < width) out.append(width - digits.size(), zero ? '0' : ' ');
    out += digits;
    i = end - 1;
  }
  return out;
}

}  // namespace rm::anim
