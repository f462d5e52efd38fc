// The explorer's guard: what stands between `raymarch explore`'s local web server and a web page
// that should not be able to drive it. Every request the server answers passes through here:
//
// - the token: a secret of 128 random bits, printed in the URL the user opens; a request without
//   it is refused (another page in the same browser cannot read that URL, so it cannot send it);
// - the Host and Origin headers: only the loopback names (and the address the user asked the
//   server to listen on) with the server's own port are accepted. A page on evil.com whose name
//   is made to resolve to 127.0.0.1 (DNS rebinding) still sends `Host: evil.com:PORT`, and is
//   refused;
// - the file root: every path a request names is relative to the folder the explorer serves, and
//   stays in it: no absolute paths, no `..`, no symbolic link leading out, no device or pipe, no
//   writing through a link;
// - request bodies: JSON of bounded size, nesting and number of values, and field readers whose
//   messages name the field and what was expected.
//
// Nothing here knows HTTP: the server passes header values and bodies as strings, and turns
// PathRefused into 403 and BadRequest into its status.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rm::explore {

// A new secret: 32 lowercase hexadecimal characters (128 bits) read from /dev/urandom through
// std::random_device.
std::string newToken();

// Whether `given` is `expected`, taking the same time whatever the first differing character
// (so the time of a refusal does not tell an attacker how much of a guess was right). An empty
// `expected` matches nothing; a `given` of another length is refused at once (the length of a
// token is no secret).
bool tokenMatches(const std::string& expected, const std::string& given);

// The names under which the server may be addressed, and its port (the port it actually listens
// on: with `--port 0`, the one the system picked).
struct HostPolicy {
  int port = 0;
  std::vector<std::string> names;  // lowercase; IPv6 addresses in brackets: "[::1]"
};

// The policy of a server listening on `listenAddress` ("" for the default, the loopback
// interface): 127.0.0.1, localhost and [::1], plus `listenAddress` itself when it is one concrete
// address ("192.168.1.5", "fe80::1"; an IPv6 address is put in brackets, as browsers write it in
// a Host header). An address meaning every interface ("0.0.0.0", "::") adds nothing: it is no name
// a browser can be pointed at, and the server cannot know under which of the machine's addresses
// or names another machine will reach it. A user who wants to open the explorer from another
// machine gives `--listen` the address that machine will type (`--listen 192.168.1.5`, then
// http://192.168.1.5:PORT/); with `--listen 0.0.0.0` it answers only under the loopback names,
// that is from this machine.
HostPolicy localHostPolicy(int port, const std::string& listenAddress);

// Whether a request's Host header value is exactly one of the policy's names, a colon and the
// policy's port (the name compared without regard to case). Anything else is refused: another
// name (what DNS rebinding sends), another port, a name with a trailing dot, spaces, a missing
// port — except on port 80, where browsers leave the port out ("Host: 127.0.0.1").
bool hostAllowed(const HostPolicy& policy, const std::string& hostHeader);

// Whether a request's Origin header value is acceptable: empty (the header is absent: a request
// the browser did not make for another page, or a same-origin GET) or exactly "http://" and an
// allowed host and port. "null" (sandboxed frames, file:// pages), https and every other origin
// are refused.
bool originAllowed(const HostPolicy& policy, const std::string& origin);

// A path a request named is not one the explorer will read or write. The message names the path
// as the user gave it and says why, in plain words.
class PathRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The folder the explorer serves, and the paths in it that requests may name.
//
// A path is relative to the root, with '/' between folders, and is refused when it is empty,
// longer than 1024 bytes, absolute, has a `..` component, a NUL or other control character, a
// backslash, or a component starting with '.' other than `.` itself (hidden files and folders:
// .git, .ssh and the like are never the explorer's business).
//
// The checks are made on the file system as it is when they are called; they guard against a web
// page naming files, not against another program of the user changing the folder meanwhile.
class FileRoot {
 public:
  static constexpr std::uintmax_t kDefaultMaxReadBytes = std::uintmax_t{256} << 20;

  // `root` made canonical (absolute, links resolved). Throws std::runtime_error when it does not
  // exist or is not a directory.
  explicit FileRoot(const std::filesystem::path& root);

  const std::filesystem::path& root() const { return root_; }

  // The canonical path of an existing regular file in the root, of at most `maxBytes` bytes. Where
  // the file is reached through symbolic links, where they lead must lie in the root (a link to
  // another file of the root is fine, a link to /etc/passwd is refused). Directories, devices,
  // pipes and sockets are refused. Throws PathRefused.
  std::filesystem::path forReading(const std::string& relative,
                                   std::uintmax_t maxBytes = kDefaultMaxReadBytes) const;

  // The absolute path to write `relative` at (to be written atomically by the caller). Its folder
  // must exist and lie in the root once its links are resolved; the one folder created when
  // missing is `renders` directly in the root, where the explorer puts renders by default. Other
  // missing folders are refused, as the command line refuses them. An existing target must be a
  // regular file and not a symbolic link, even one leading into the root: writing through links
  // is how files elsewhere get destroyed. Throws PathRefused.
  std::filesystem::path forWriting(const std::string& relative) const;

  // `p` (absolute, or relative to the root) as a name relative to the root with '/' between
  // folders, as requests name files: root()/"renders/a.png" gives "renders/a.png". Throws
  // PathRefused when `p` is not in the root.
  std::string relativeName(const std::filesystem::path& p) const;

  // The regular files in the root whose names end in one of `extensions` (".yaml" or "yaml", any
  // case), sorted, with '/' between folders: those directly in the root, and in folders up to
  // `maxDepth` levels below it (0: the root's own files only). Symbolic links to folders are not
  // followed; a link to a file is listed when it leads to a regular file in the root. Hidden
  // files and folders, and names the checks above would refuse, are left out. At most 1000 names
  // (the first 1000 in order); the walk stops after 100000 entries of a huge tree.
  std::vector<std::string> list(const std::vector<std::string>& extensions, int maxDepth) const;

 private:
  std::filesystem::path root_;
};

// A request the server refuses with `status` (400: malformed; 413: too large) and a message that
// says what was wrong.
class BadRequest : public std::runtime_error {
 public:
  BadRequest(int status, const std::string& message)
      : std::runtime_error(message), status(status) {}
  int status;
};

// A request body read as a JSON object. An empty body (or only white space) is `{}`. Refused:
// more than `maxBytes` bytes (413), text that is not JSON (400, "the request body is not JSON:
// ..." with the parser's message), JSON other than an object, nesting deeper than 32 levels,
// strings longer than 1 MiB, more than 100000 values (each 400). The limits are checked while the
// parser reads, so a hostile body is refused before it is built.
nlohmann::json parseRequestBody(const std::string& body, size_t maxBytes = 1 << 20);

// The field `name` of a request body (an object), checked. Each throws BadRequest(400) naming the
// field and what was expected: "'position': expected a list of 3 numbers, got a string"; a
// missing field is "'fov' is missing: expected a number". Numbers must be finite and at most 1e9
// in magnitude.
double numberField(const nlohmann::json& body, const char* name);
std::string stringField(const nlohmann::json& body, const char* name);
std::array<double, 3> vec3Field(const nlohmann::json& body, const char* name);

}  // namespace rm::explore
