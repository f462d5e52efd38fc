#include "cluster/checkpoint.h"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "cluster/protocol.h"
#include "io/atomic_file.h"

namespace rm::cluster {
namespace {

constexpr char kMagic[8] = {'R', 'M', 'C', 'K', 'P', 'T', '2', 0};
constexpr uint32_t kRecordMagic = 0x4b434d52;  // "RMCK"

// A 64-bit checksum eight bytes at a time (FNV-style multiply and a rotation; several GB/s, so
// that checkpointing a task's film costs little beside rendering it). Not cryptographic: it
// catches torn and damaged records.
uint64_t fnv(const void* data, size_t n, uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const uint8_t*>(data);
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0x100000001b3ull;
    h ^= h >> 29;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h ^ (h >> 32);
}

template <class T>
void put(std::vector<uint8_t>& out, const T& v) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

template <class T>
bool get(const std::vector<uint8_t>& in, size_t& at, T& v) {
  if (in.size() - at < sizeof(T) || at > in.size()) return false;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}

std::vector<uint8_t> header(uint64_t hash, const std::vector<schedule::Task>& tasks) {
  std::vector<uint8_t> h(kMagic, kMagic + 8);
  put(h, hash);
  put(h, static_cast<uint32_t>(tasks.size()));
  for (const schedule::Task& t : tasks) {
    put(h, t.rect.x0), put(h, t.rect.y0), put(h, t.rect.x1), put(h, t.rect.y1);
    put(h, t.estimate);
  }
  put(h, fnv(h.data(), h.size()));
  return h;
}

void writeAllOrThrow(int fd, const std::vector<uint8_t>& b, const std::string& path) {
  try {
    io::writeAll(fd, b.data(), b.size());
  } catch (const io::FileError& e) {
    throw io::FileError("cannot write the checkpoint '" + path + "': " + e.what());
  }
}

}  // namespace

uint64_t jobHash(const RenderJob& job, bool auxiliary) {
  uint64_t h = fnv(job.scene.get(), sizeof(CompiledScene));
  const SampleRange s = jobSamples(job);
  h = fnv(&s.begin, sizeof s.begin, h);
  h = fnv(&s.end, sizeof s.end, h);
  const uint8_t aux = auxiliary ? 1 : 0;
  return fnv(&aux, 1, h);
}

std::string checkpointPath(const std::string& output) { return output + ".ckpt"; }

CheckpointWriter::CheckpointWriter(const std::string& path, uint64_t hash,
                                   const std::vector<schedule::Task>& tasks, bool resumed,
                                   size_t validBytes)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (resumed ? O_APPEND : O_TRUNC), 0644);
  if (fd_ < 0)
    throw io::FileError("cannot write the checkpoint '" + path + "': " + std::strerror(errno));
  if (resumed && ::ftruncate(fd_, static_cast<off_t>(validBytes)) != 0)
    throw io::FileError("cannot write the checkpoint '" + path + "': " + std::strerror(errno));
  if (!resumed) writeAllOrThrow(fd_, header(hash, tasks), path_);
}

CheckpointWriter::~CheckpointWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointWriter::record(int task, const FilmRegion& film) {
  ResultMessage r;
  r.id = task;
  r.film = film;
  recordEncoded(task, encodeResult(r));
}

void CheckpointWriter::recordEncoded(int task, const std::vector<uint8_t>& body) {
  // Head, body and checksum in one writev (the body is not copied): the page cache keeps the
  // record if the process dies.
  std::vector<uint8_t> head;
  put(head, kRecordMagic);
  put(head, static_cast<uint32_t>(task));
  put(head, static_cast<uint64_t>(body.size()));
  const uint64_t sum = fnv(body.data(), body.size());
  iovec parts[3] = {{head.data(), head.size()},
                    {const_cast<uint8_t*>(body.data()), body.size()},
                    {const_cast<uint64_t*>(&sum), sizeof sum}};
  size_t total = head.size() + body.size() + sizeof sum, done = 0;
  int first = 0;
  while (done < total) {
    const ssize_t n = ::writev(fd_, parts + first, 3 - first);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw io::FileError("cannot write the checkpoint '" + path_ + "': " + std::strerror(errno));
    done += static_cast<size_t>(n);
    size_t left = static_cast<size_t>(n);
    while (first < 3 && left >= parts[first].iov_len) left -= parts[first++].iov_len;
    if (first < 3) {
      parts[first].iov_base = static_cast<uint8_t*>(parts[first].iov_base) + left;
      parts[first].iov_len -= left;
    }
  }
}

void CheckpointWriter::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

std::optional<LoadedCheckpoint> loadCheckpoint(const std::string& path, uint64_t hash, int w, int h,
                                               std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (why) *why = "there is no checkpoint '" + path + "'";
    return std::nullopt;
  }
  const std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), {});
  size_t at = 8;
  uint64_t fileHash = 0;
  uint32_t n = 0;
  if (b.size() < 8 || std::memcmp(b.data(), kMagic, 8) != 0 || !get(b, at, fileHash) ||
      !get(b, at, n)) {
    if (why) *why = "'" + path + "' is not a raymarch checkpoint";
    return std::nullopt;
  }
  if (fileHash != hash) {
    if (why) *why = "the checkpoint '" + path + "' is of another scene or sample count";
    return std::nullopt;
  }
  LoadedCheckpoint out;
  for (uint32_t i = 0; i < n; ++i) {
    schedule::Task t;
    if (!get(b, at, t.rect.x0) || !get(b, at, t.rect.y0) || !get(b, at, t.rect.x1) ||
        !get(b, at, t.rect.y1) || !get(b, at, t.estimate)) {
      if (why) *why = "the checkpoint '" + path + "' is cut short in its header";
      return std::nullopt;
    }
    out.tasks.push_back(t);
  }
  uint64_t sum = 0;
  const size_t headEnd = at;
  if (!get(b, at, sum) || sum != fnv(b.data(), headEnd)) {
    if (why) *why = "the checkpoint '" + path + "' has a damaged header";
    return std::nullopt;
  }
  std::vector<bool> seen(n, false);
  out.validBytes = at;
  while (at < b.size()) {
    const size_t start = at;
    uint32_t magic = 0, task = 0;
    uint64_t size = 0, check = 0;
    if (!get(b, at, magic) || magic != kRecordMagic || !get(b, at, task) || !get(b, at, size) ||
        task >= n || size > b.size() - at || b.size() - at - size < sizeof check) {
      out.ignoredBytes = b.size() - start;
      // Torn: the file ends inside the record (a run stopped while writing it). Otherwise the
      // record's head is damaged.
      out.damaged = magic == kRecordMagic ? task >= n : b.size() - start >= sizeof magic;
      break;
    }
    std::vector<uint8_t> body(b.begin() + static_cast<long>(at),
                              b.begin() + static_cast<long>(at + size));
    at += size;
    get(b, at, check);
    if (check != fnv(body.data(), body.size())) {
      out.ignoredBytes = b.size() - start;
      out.damaged = true;
      break;
    }
    ResultMessage r;
    try {
      r = decodeResult(body, w, h);
    } catch (const std::exception&) {
      out.ignoredBytes = b.size() - start;
      out.damaged = true;
      break;
    }
    out.validBytes = at;
    if (r.film.rect() != out.tasks[task].rect || seen[task]) continue;
    seen[task] = true;
    out.done.emplace_back(static_cast<int>(task), std::move(r.film));
  }
  return out;
}

}  // namespace rm::cluster
