// The checked YAML reader of scene files: values of the expected type and range, map keys that
// must all be known, and errors that name the file, line and column (or the --set edit that put a
// value there).
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/suggest.h"
#include "scene/parser_internal.h"

namespace rm {

SceneError::SceneError(const std::string& file, int line, int column, const std::string& what)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ":" +
                                        std::to_string(column) + ": error: " + what
                                  : file + ": error: " + what),
      file_(file),
      line_(line),
      column_(column) {}

namespace parsing {

namespace {

// "1e9", "0.5", "179": numbers in messages as a person would write them.
std::string format(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string out(buf);
  const size_t e = out.find("e+");
  if (e != std::string::npos) out.erase(e + 1, out[e + 2] == '0' ? 2 : 1);  // 1e+09 -> 1e9
  const size_t m = out.find("e-0");
  if (m != std::string::npos) out.erase(m + 2, 1);  // 1e-05 -> 1e-5
  return out;
}

// A plain decimal number: [+-] digits [. digits] [e [+-] digits], at least one digit before the
// exponent (so no inf, nan, hex or octal). Out of double's range: +-inf or 0, which the range
// and representability checks then refuse.
bool decimal(const std::string& s, double& v) {
  size_t i = 0, digits = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  bool negativeExponent = false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) negativeExponent = s[i++] == '-';
    size_t exponentDigits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exponentDigits;
    if (exponentDigits == 0) return false;
  }
  if (i != s.size()) return false;
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(b, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) {
    const double sign = s[0] == '-' ? -1.0 : 1.0;
    // Underflow: the smallest non-zero magnitude, which the representability check refuses.
    v = negativeExponent ? sign * std::numeric_limits<double>::denorm_min()
                         : sign * std::numeric_limits<double>::infinity();
    return true;
  }
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

void Reader::fail(const YAML::Node& n, const std::string& what) const {
  for (const auto& [value, origin] : edited_)
    if (value.is(n)) throw SceneError(origins_[origin], 0, 0, what);
  if (n.IsNull())
    for (const auto& [value, keyMark] : nullValues_)
      if (value.is(n)) fail(keyMark, what);
  fail(n.Mark(), what);
}

bool Reader::fromEdit(const YAML::Node& n) const {
  for (const auto& [value, origin] : edited_)
    if (value.is(n)) return true;
  return false;
}

void Reader::failAtKey(const YAML::Mark& keyMark, const YAML::Node& value,
                       const std::string& what) const {
  for (const auto& [v, origin] : edited_)
    if (v.is(value)) throw SceneError(origins_[origin], 0, 0, what);
  fail(keyMark, what);
}

void Reader::noteEdited(const YAML::Node& value, const std::string& origin) {
  // The value has passed the input limits (input_limits.h), so this walk is bounded.
  origins_.push_back(origin);
  const size_t id = origins_.size() - 1;
  std::vector<YAML::Node> todo{value};
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    edited_.emplace_back(n, id);
    if (n.IsSequence() || n.IsMap())
      for (auto it = n.begin(); it != n.end(); ++it) todo.push_back(n.IsMap() ? it->second : *it);
  }
}
std::string Reader::show(const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string& v = n.Scalar();
    return "'" + (v.size() > 40 ? v.substr(0, 40) + "..." : v) + "'";
  }
  if (n.IsSequence())
    return n.size() == 0 ? "an empty list" : "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a map";
  return "nothing";
}

void Reader::plain(const YAML::Node& n, const std::string& what) const {
  const std::string& tag = n.Tag();
  if (tag.empty() || tag == "?") return;
  if (tag == "!")
    fail(n, what + ": expected a plain value, got the quoted string " + show(n) +
                " (scene values are written without quotes)");
  fail(n, what + ": YAML tags are not supported (got '" + tag + "')");
}

std::string Reader::key(const YAML::Node& k, const std::string& what) const {
  if (!k.IsScalar())
    fail(k, what + ": keys are names, got " + (k.IsNull() ? std::string("an empty key") : show(k)));
  plain(k, what);
  return k.Scalar();
}

float Reader::number(const YAML::Node& n, const std::string& what, float lo, float hi,
                     bool exclusiveLo) const {
  plain(n, what);
  hint(n, ValueHint::Float, lo, hi);
  double v = 0.0;
  if (!n.IsScalar() || !decimal(n.Scalar(), v))
    fail(n, what + ": expected a number, got " + show(n));
  checkRange(n, what, v, lo, hi, exclusiveLo);
  if (v != 0.0 && std::fabs(v) < static_cast<double>(std::numeric_limits<float>::min()))
    fail(n, what + ": " + n.Scalar() +
                " is too small to represent (the smallest non-zero magnitude is 1.2e-38)");
  return static_cast<float>(v);
}

int Reader::integer(const YAML::Node& n, const std::string& what, int lo, int hi) const {
  plain(n, what);
  hint(n, ValueHint::Int, static_cast<float>(lo), static_cast<float>(hi));
  // Decimal only: yaml-cpp's own conversion reads 010 as octal 8 and 0x10 as 16.
  long long v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    const std::string& s = n.Scalar();
    const char *b = s.data(), *e = s.data() + s.size();
    if (e - b > 1 && b[0] == '+' && b[1] >= '0' && b[1] <= '9') ++b;
    const auto [end, ec] = std::from_chars(b, e, v, 10);
    ok = end == e && (ec == std::errc() || ec == std::errc::result_out_of_range);
    if (ec == std::errc::result_out_of_range) v = s[0] == '-' ? lo - 1LL : hi + 1LL;
  }
  if (!ok) fail(n, what + ": expected an integer, got " + show(n));
  if (v < lo || v > hi)
    fail(n, what + ": expected an integer from " + std::to_string(lo) + " to " +
                std::to_string(hi) + ", got " + n.Scalar());
  for (const auto& [value, origin] : edited_)
    if (value.is(n)) integerOrigins_.insert(origins_[origin]);
  return static_cast<int>(v);
}

std::string Reader::word(const YAML::Node& n, const std::string& what,
                         const std::vector<std::string>& allowed) const {
  plain(n, what);
  hint(n, ValueHint::Choice, kNoMin, kNoMax, &allowed);
  if (n.IsScalar()) {
    for (const auto& a : allowed)
      if (n.Scalar() == a) return a;
  }
  std::string list;
  for (size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + allowed[i];
  fail(n, what + ": expected one of " + list + ", got " + show(n));
}

std::vector<float> Reader::vector(const YAML::Node& n, const std::string& what, int count, float lo,
                                  float hi, bool exclusiveLo) const {
  plain(n, what);
  if (count == 3) hint(n, ValueHint::Vec3, lo, hi);
  if (!n.IsSequence() || static_cast<int>(n.size()) != count)
    fail(n, what + ": expected a list of " + std::to_string(count) + " numbers, got " + show(n));
  std::vector<float> v;
  for (size_t i = 0; i < n.size(); ++i)
    v.push_back(number(n[i], what + "[" + std::to_string(i) + "]", lo, hi, exclusiveLo));
  return v;
}

void Reader::hint(const YAML::Node& n, ValueHint::Kind kind, float lo, float hi,
                  const std::vector<std::string>* choices) const {
  if (!hints_) return;
  ValueHint h;
  h.line = n.Mark().line;
  h.column = n.Mark().column;
  h.kind = kind;
  h.lo = lo;
  h.hi = hi;
  if (choices) h.choices = *choices;
  h.edited = fromEdit(n);
  hints_->push_back(std::move(h));
}

Vec3f Reader::direction(const YAML::Node& n, const std::string& what) const {
  const Vec3f v = vec3(n, what);
  const double x = v.x, y = v.y, z = v.z, len = std::sqrt(x * x + y * y + z * z);
  if (!(len > 0.0)) fail(n, what + ": expected a non-zero vector, got [0, 0, 0]");
  return Vec3f(static_cast<float>(x / len), static_cast<float>(y / len),
               static_cast<float>(z / len));
}

void Reader::checkRange(const YAML::Node& n, const std::string& what, double v, float lo, float hi,
                        bool exclusiveLo) const {
  const bool low = exclusiveLo ? !(v > lo) : v < lo;
  if (!low && v <= hi) return;
  fail(n, what + ": expected a number " + (exclusiveLo ? "greater than " : "from ") + format(lo) +
              (exclusiveLo ? " and at most " : " to ") + format(hi) + ", got " + n.Scalar());
}

MapReader::MapReader(Reader& r, const YAML::Node& node, std::string what)
    : r_(r), node_(node), what_(std::move(what)) {
  if (node.IsNull()) return;
  r.plain(node, what_);
  if (!node.IsMap()) r.fail(node, what_ + ": expected a map of keys, got " + Reader::show(node));
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = r.key(it->first, what_);
    if (entries_.count(key)) r.fail(it->first, what_ + ": key '" + key + "' is given twice");
    entries_[key] = {it->second, it->first.Mark()};
    r.noteValue(it->second, it->first.Mark());
  }
}

std::optional<YAML::Node> MapReader::get(const std::string& key) {
  asked_.push_back(key);
  r_.noteAsked(node_, key);
  auto it = entries_.find(key);
  if (it == entries_.end()) return std::nullopt;
  used_.insert(key);
  return it->second.first;
}

void MapReader::finish() {
  for (const auto& [key, entry] : entries_) {
    if (used_.count(key)) continue;
    std::string list;
    for (size_t i = 0; i < asked_.size(); ++i) list += (i ? ", " : "") + asked_[i];
    r_.failAtKey(entry.second, entry.first,
                 "unknown key '" + key + "' in " + what_ + didYouMean(key, asked_) +
                     (list.empty() ? "" : "; expected one of: " + list));
  }
}

AxisAngle axisAngle(Reader& r, const YAML::Node& n, const std::string& what) {
  MapReader m(r, n, what);
  auto axis = m.get("axis");
  auto angle = m.get("angle");
  m.finish();
  if (!axis || !angle) r.fail(n, what + ": expected 'axis' and 'angle' (degrees)");
  return {r.direction(*axis, what + ".axis"), r.number(*angle, what + ".angle")};
}

// A node's path for a message, its middle elided when deep nesting makes it long.
std::string shortPath(const std::string& what) {
  if (what.size() <= 80) return what;
  return what.substr(0, 30) + "..." + what.substr(what.size() - 40);
}

}  // namespace parsing

}  // namespace rm
