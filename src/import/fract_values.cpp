#include "import/fract_values.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace rm::fract {

bool parseNumber(const std::string& token, double& out) {
  if (token.empty() || token.size() > 64) return false;
  std::string t = token;
  for (char& c : t)
    if (c == ',') c = '.';
  errno = 0;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && errno == 0 && std::isfinite(out);
}

namespace {

std::vector<std::string> tokens(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

}  // namespace

const FractValue* SectionValues::find(const std::string& key) {
  used_.insert(key);
  if (section_ == nullptr) return nullptr;
  auto it = section_->keys.find(key);
  return it == section_->keys.end() ? nullptr : &it->second;
}

bool SectionValues::has(const std::string& key) const {
  return section_ != nullptr && section_->keys.count(key) != 0;
}

int SectionValues::line(const std::string& key) const {
  if (section_ == nullptr) return 0;
  auto it = section_->keys.find(key);
  return it == section_->keys.end() ? section_->line : it->second.line;
}

void SectionValues::fail(const FractValue& v, const std::string& what) const {
  throw FractError(file_.file, v.line, v.column, what);
}

std::vector<double> SectionValues::numbers(const FractValue& v, const std::string& key,
                                           size_t count) const {
  const auto t = tokens(v.text);
  std::vector<double> out(t.size());
  bool ok = t.size() == count;
  for (size_t i = 0; ok && i < t.size(); ++i) ok = parseNumber(t[i], out[i]);
  if (!ok || out.size() != count) {
    const std::string shape = count == 1 ? "a number" : std::to_string(count) + " numbers";
    fail(v, key + ": expected " + shape + ", got '" + v.text.substr(0, 60) + "'");
  }
  for (double x : out)
    if (std::fabs(x) > 1e9) fail(v, key + ": " + v.text + " is beyond the scene's range (1e9)");
  return out;
}

double SectionValues::number(const std::string& key, double def) {
  const FractValue* v = find(key);
  return v ? numbers(*v, key, 1)[0] : def;
}

int SectionValues::integer(const std::string& key, int def) {
  const FractValue* v = find(key);
  if (v == nullptr) return def;
  const double x = numbers(*v, key, 1)[0];
  if (x != std::floor(x) || std::fabs(x) > 1e7)
    fail(*v, key + ": expected a whole number, got '" + v->text + "'");
  return static_cast<int>(x);
}

Vec3d SectionValues::vec3(const std::string& key, Vec3d def) {
  const FractValue* v = find(key);
  if (v == nullptr) return def;
  const auto n = numbers(*v, key, 3);
  return Vec3d(n[0], n[1], n[2]);
}

bool SectionValues::flag(const std::string& key, bool def) {
  const FractValue* v = find(key);
  if (v == nullptr) return def;
  if (v->text == "true" || v->text == "1") return true;
  if (v->text == "false" || v->text == "0") return false;
  fail(*v, key + ": expected true or false, got '" + v->text.substr(0, 60) + "'");
}

int SectionValues::choice(const std::string& key, const std::vector<std::string>& words, int def) {
  const FractValue* v = find(key);
  if (v == nullptr) return def;
  for (size_t i = 0; i < words.size(); ++i)
    if (v->text == words[i]) return static_cast<int>(i);
  double x = 0.0;
  if (parseNumber(v->text, x) && x == std::floor(x) && x >= 0.0 &&
      x < static_cast<double>(words.size()))
    return static_cast<int>(x);
  std::string list;
  for (const std::string& w : words) list += (list.empty() ? "" : ", ") + w;
  fail(*v,
       key + ": expected one of " + list + " (or its number), got '" + v->text.substr(0, 60) + "'");
}

Vec3d SectionValues::colour(const std::string& key, Vec3d def) {
  const FractValue* v = find(key);
  if (v == nullptr) return def;
  const auto t = tokens(v->text);
  double c[3] = {0, 0, 0};
  bool ok = t.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) {
    char* end = nullptr;
    const long x = t[i].size() <= 4 ? std::strtol(t[i].c_str(), &end, 16) : -1;
    ok = x >= 0 && end == t[i].c_str() + t[i].size();
    c[i] = static_cast<double>(x) / 65535.0;
  }
  if (!ok)
    fail(*v, key + ": expected a colour as three hexadecimal numbers from 0 to ffff, got '" +
                 v->text.substr(0, 60) + "'");
  return Vec3d(c[0], c[1], c[2]);
}

std::string SectionValues::text(const std::string& key, const std::string& def) {
  const FractValue* v = find(key);
  return v ? v->text : def;
}

void SectionValues::approximate(const std::string& key, const std::string& how) {
  notes_.push_back(ImportNote{line(key), key, how, false});
}

void SectionValues::ignore(const std::string& key, const std::string& why) {
  used_.insert(key);
  notes_.push_back(ImportNote{line(key), key, why, true});
}

std::vector<std::string> SectionValues::unread() const {
  std::vector<std::string> out;
  if (section_ == nullptr) return out;
  for (const std::string& k : section_->order)
    if (used_.count(k) == 0) out.push_back(k);
  return out;
}

}  // namespace rm::fract
