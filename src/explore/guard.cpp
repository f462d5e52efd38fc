#include "explore/guard.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <random>
#include <system_error>

namespace rm::explore {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

constexpr size_t kMaxPathBytes = 1024;
constexpr size_t kMaxListed = 1000;
constexpr size_t kMaxListVisits = 100000;

// A path as the user gave it, fit for a message: quoted, control characters written as \xNN, cut
// after 200 bytes.
std::string shown(const std::string& path) {
  std::string s = "'";
  for (const char c : path) {
    if (s.size() > 200) {
      s += "...";
      break;
    }
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      s += hex;
    } else {
      s += c;
    }
  }
  return s + "'";
}

std::string outsideMessage(const std::string& relative, const fs::path& root) {
  return shown(relative) + " is outside the folder the explorer serves (" + root.string() + ")";
}

// Why `relative` is not a path a request may name, as a message; empty when it is well formed.
// Only its text is looked at here.
std::string whyMalformed(const std::string& relative, const fs::path& root) {
  if (relative.empty()) return "an empty path names no file";
  if (relative.size() > kMaxPathBytes)
    return shown(relative) + " is longer than " + std::to_string(kMaxPathBytes) + " bytes";
  for (const char c : relative) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return shown(relative) + " contains a control character";
    if (c == '\\') return shown(relative) + " contains a backslash (folders are separated by '/')";
  }
  if (relative.front() == '/') return outsideMessage(relative, root) + ": paths are relative to it";
  size_t begin = 0;
  while (begin <= relative.size()) {
    const size_t end = std::min(relative.find('/', begin), relative.size());
    const std::string component = relative.substr(begin, end - begin);
    if (component == "..") return outsideMessage(relative, root);
    if (component.size() > 1 && component.front() == '.')
      return shown(relative) + " names a hidden file or folder (one whose name starts with '.'), " +
             "which the explorer leaves alone";
    begin = end + 1;
  }
  return "";
}

void checkWellFormed(const std::string& relative, const fs::path& root) {
  const std::string why = whyMalformed(relative, root);
  if (!why.empty()) throw PathRefused(why);
}

// Whether `p` is `root` or lies below it (both absolute and normal), compared component by
// component: /srv/ab is not in /srv/a.
bool inside(const fs::path& root, const fs::path& p) {
  return std::mismatch(root.begin(), root.end(), p.begin(), p.end()).first == root.end();
}

}  // namespace

std::string newToken() {
  // The file named explicitly: libstdc++'s default source may be the CPU's RDRAND instead.
  std::random_device device("/dev/urandom");
  std::string token;
  for (int i = 0; i < 4; ++i) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(device()));
    token += part;
  }
  return token;
}

bool tokenMatches(const std::string& expected, const std::string& given) {
  if (expected.empty() || given.size() != expected.size()) return false;
  // Every character is compared, whatever the first difference: no early return.
  unsigned char difference = 0;
  for (size_t i = 0; i < expected.size(); ++i)
    difference |= static_cast<unsigned char>(expected[i] ^ given[i]);
  return difference == 0;
}

HostPolicy localHostPolicy(int port, const std::string& listenAddress) {
  HostPolicy policy{port, {"127.0.0.1", "localhost", "[::1]"}};
  std::string name = lowercase(listenAddress);
  if (name.find(':') != std::string::npos && name.front() != '[') name = "[" + name + "]";
  const bool everyInterface = name.empty() || name == "0.0.0.0" || name == "[::]";
  if (!everyInterface &&
      std::find(policy.names.begin(), policy.names.end(), name) == policy.names.end())
    policy.names.push_back(name);
  return policy;
}

bool hostAllowed(const HostPolicy& policy, const std::string& hostHeader) {
  const std::string host = lowercase(hostHeader);
  std::string portSuffix = ":";
  portSuffix += std::to_string(policy.port);
  for (const std::string& name : policy.names) {
    if (host == name + portSuffix) return true;
    if (policy.port == 80 && host == name) return true;  // browsers leave the default port out
  }
  return false;
}

bool originAllowed(const HostPolicy& policy, const std::string& origin) {
  if (origin.empty()) return true;
  const std::string scheme = "http://";
  const std::string lowered = lowercase(origin);
  if (lowered.compare(0, scheme.size(), scheme) != 0) return false;
  return hostAllowed(policy, lowered.substr(scheme.size()));
}

FileRoot::FileRoot(const fs::path& root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec) throw std::runtime_error("'" + root.string() + "' cannot be served: " + ec.message());
  if (!fs::is_directory(root_, ec))
    throw std::runtime_error("'" + root.string() + "' cannot be served: it is not a folder");
}

fs::path FileRoot::forReading(const std::string& relative, std::uintmax_t maxBytes) const {
  checkWellFormed(relative, root_);
  const std::string name = shown(relative);
  std::error_code ec;
  // Every link on the way resolved: where the file really is.
  const fs::path path = fs::canonical(root_ / relative, ec);
  if (ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory)
    throw PathRefused(name + " does not exist in the folder the explorer serves (" +
                      root_.string() + ")");
  if (ec) throw PathRefused(name + " cannot be read: " + ec.message());
  if (!inside(root_, path))
    throw PathRefused(name + " leads outside the folder the explorer serves (" + root_.string() +
                      ")");
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw PathRefused(name + " is a folder, not a file");
  if (!fs::is_regular_file(status))
    throw PathRefused(name + " is not a regular file (it is a device, a pipe or a socket)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw PathRefused(name + " cannot be read: " + ec.message());
  if (size > maxBytes)
    throw PathRefused(name + " is " + std::to_string(size) + " bytes; the explorer reads at most " +
                      std::to_string(maxBytes));
  return path;
}

fs::path FileRoot::forWriting(const std::string& relative) const {
  checkWellFormed(relative, root_);
  const std::string name = shown(relative);
  const fs::path target = (root_ / relative).lexically_normal();
  const fs::path fileName = target.filename();
  if (fileName.empty() || fileName == ".") throw PathRefused(name + " names a folder, not a file");
  const fs::path folder = target.parent_path();
  const std::string folderName = shown(folder.lexically_relative(root_).generic_string());
  std::error_code ec;
  // The default place of renders is made when missing (only there: a typing mistake elsewhere
  // should not leave folders behind).
  if (folder == root_ / "renders" && !fs::exists(fs::symlink_status(folder, ec)))
    fs::create_directory(folder, ec);
  const fs::path realFolder = fs::canonical(folder, ec);
  if (ec == std::errc::no_such_file_or_directory)
    throw PathRefused(name + " cannot be written: the folder " + folderName +
                      " does not exist (the explorer creates only 'renders')");
  if (ec) throw PathRefused(name + " cannot be written: " + ec.message());
  if (!inside(root_, realFolder))
    throw PathRefused(name + " leads outside the folder the explorer serves (" + root_.string() +
                      ")");
  if (!fs::is_directory(realFolder, ec))
    throw PathRefused(name + " cannot be written: " + folderName + " is not a folder");
  const fs::path path = realFolder / fileName;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw PathRefused(name + " cannot be written: " + ec.message());
  if (fs::is_symlink(status))
    throw PathRefused(name + " is a symbolic link; the explorer does not write through links");
  if (fs::is_directory(status)) throw PathRefused(name + " is a folder, not a file");
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw PathRefused(name + " is not a regular file (it is a device, a pipe or a socket)");
  return path;
}

std::string FileRoot::relativeName(const fs::path& p) const {
  fs::path path = (p.is_absolute() ? p : root_ / p).lexically_normal();
  if (!inside(root_, path)) {
    // Perhaps the same place by another way (a link above the root): where it really is.
    std::error_code ec;
    path = fs::weakly_canonical(path, ec);
    if (ec || !inside(root_, path)) throw PathRefused(outsideMessage(p.string(), root_));
  }
  return path.lexically_relative(root_).generic_string();
}

namespace {

bool hasSuffix(const std::string& name, const std::vector<std::string>& suffixes) {
  const std::string lowered = lowercase(name);
  for (const std::string& suffix : suffixes)
    if (lowered.size() >= suffix.size() &&
        lowered.compare(lowered.size() - suffix.size(), suffix.size(), suffix) == 0)
      return true;
  return false;
}

// Whether a listed entry is a file forReading would accept: a regular file, or a link leading to
// one in the root.
bool readable(const fs::path& root, const fs::path& entry, const fs::file_status& status) {
  if (fs::is_regular_file(status)) return true;
  if (!fs::is_symlink(status)) return false;
  std::error_code ec;
  const fs::path real = fs::canonical(entry, ec);
  return !ec && inside(root, real) && fs::is_regular_file(real, ec);
}

}  // namespace

std::vector<std::string> FileRoot::list(const std::vector<std::string>& extensions,
                                        int maxDepth) const {
  std::vector<std::string> suffixes;
  for (const std::string& e : extensions)
    suffixes.push_back(lowercase(e.empty() || e.front() == '.' ? e : "." + e));
  std::vector<std::string> names;
  std::error_code ec;
  // Links to folders are not followed (the iterator's default): a link to / lists nothing.
  fs::recursive_directory_iterator it(root_, fs::directory_options::skip_permission_denied, ec);
  for (size_t visited = 0;
       !ec && it != fs::recursive_directory_iterator() && visited < kMaxListVisits;
       it.increment(ec), ++visited) {
    const std::string name = it->path().lexically_relative(root_).generic_string();
    const bool refused = !whyMalformed(name, root_).empty();
    std::error_code statusError;
    const fs::file_status status = it->symlink_status(statusError);
    if (fs::is_directory(status)) {
      if (refused || it.depth() >= maxDepth) it.disable_recursion_pending();
    } else if (!refused && !statusError && hasSuffix(name, suffixes) &&
               readable(root_, it->path(), status)) {
      names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  if (names.size() > kMaxListed) names.resize(kMaxListed);
  return names;
}

namespace {

constexpr int kMaxJsonDepth = 32;
constexpr size_t kMaxJsonString = size_t{1} << 20;
constexpr size_t kMaxJsonValues = 100000;
constexpr double kMaxMagnitude = 1e9;

// What a JSON value is, for messages: "a string", "a list of 2 values", "null".
std::string typeName(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return "a string";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "a number";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "a list of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
    default:
      return "binary data";
  }
}

std::string shownNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// The parser's message without its "[json.exception.parse_error.101] " prefix, which means
// nothing to the user.
std::string parserMessage(const json::exception& e) {
  std::string message = e.what();
  const size_t end = message.find("] ");
  if (message.rfind("[json.exception.", 0) == 0 && end != std::string::npos)
    message.erase(0, end + 2);
  return message;
}

}  // namespace

json parseRequestBody(const std::string& body, size_t maxBytes) {
  if (body.size() > maxBytes)
    throw BadRequest(413, "the request body is " + std::to_string(body.size()) +
                              " bytes; at most " + std::to_string(maxBytes) + " are accepted");
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  // Called by the parser at each value as it reads: a refusal stops it there, before a hostile
  // body is built (the exception goes through the parser).
  size_t values = 0;
  const json::parser_callback_t limits = [&values](int depth, json::parse_event_t event,
                                                   json& parsed) {
    using Event = json::parse_event_t;
    if ((event == Event::object_start || event == Event::array_start) && depth >= kMaxJsonDepth)
      throw BadRequest(400, "the request body is nested more than " +
                                std::to_string(kMaxJsonDepth) + " levels deep");
    if ((event == Event::object_start || event == Event::array_start || event == Event::value) &&
        ++values > kMaxJsonValues)
      throw BadRequest(
          400, "the request body has more than " + std::to_string(kMaxJsonValues) + " values");
    if ((event == Event::key || event == Event::value) && parsed.is_string() &&
        parsed.get_ref<const std::string&>().size() > kMaxJsonString)
      throw BadRequest(400, "the request body has a string longer than " +
                                std::to_string(kMaxJsonString) + " bytes");
    return true;
  };
  json parsed;
  try {
    parsed = json::parse(body, limits);
  } catch (const json::exception& e) {
    throw BadRequest(400, "the request body is not JSON: " + parserMessage(e));
  }
  if (!parsed.is_object())
    throw BadRequest(400,
                     "the request body must be a JSON object ({...}), not " + typeName(parsed));
  return parsed;
}

namespace {

std::string quoted(const char* name) { return std::string("'") + name + "'"; }

const json& field(const json& body, const char* name, const char* expected) {
  if (!body.is_object())
    throw BadRequest(400, "the request body must be a JSON object ({...}), not " + typeName(body));
  const auto it = body.find(name);
  if (it == body.end()) throw BadRequest(400, quoted(name) + " is missing: expected " + expected);
  return *it;
}

// `v` as a double when finite and at most 1e9 in magnitude; `what` names it in messages.
double boundedNumber(const json& v, const std::string& what) {
  const double x = v.get<double>();
  if (!std::isfinite(x) || std::abs(x) > kMaxMagnitude)
    throw BadRequest(400, what + ": expected a number between -1e9 and 1e9, got " + shownNumber(x));
  return x;
}

}  // namespace

double numberField(const json& body, const char* name) {
  const json& v = field(body, name, "a number");
  if (!v.is_number())
    throw BadRequest(400, quoted(name) + ": expected a number, got " + typeName(v));
  return boundedNumber(v, quoted(name));
}

std::string stringField(const json& body, const char* name) {
  const json& v = field(body, name, "a string");
  if (!v.is_string())
    throw BadRequest(400, quoted(name) + ": expected a string, got " + typeName(v));
  return v.get<std::string>();
}

std::array<double, 3> vec3Field(const json& body, const char* name) {
  const char* expected = "a list of 3 numbers";
  const json& v = field(body, name, expected);
  if (!v.is_array() || v.size() != 3)
    throw BadRequest(400, quoted(name) + ": expected " + expected + ", got " + typeName(v));
  std::array<double, 3> result{};
  for (size_t i = 0; i < 3; ++i) {
    const std::string item = quoted(name) + " item " + std::to_string(i + 1);
    if (!v[i].is_number())
      throw BadRequest(400, quoted(name) + ": expected " + expected + ", got " + typeName(v[i]) +
                                " as item " + std::to_string(i + 1));
    result[i] = boundedNumber(v[i], item);
  }
  return result;
}

}  // namespace rm::explore
