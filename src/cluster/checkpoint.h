// A still's checkpoint, beside its output (NAME.png.ckpt): a header naming the job (a hash of the
// compiled scene and samples, and the task list itself, since a split by timed estimates differs
// from run to run) and one record per finished task (its index and film, as sent by its rank),
// each with a checksum. Records are appended as tasks finish; a record cut short by a crash fails
// its checksum and it and what follows are ignored. `--resume` merges the recorded films and
// renders only the other tasks: merges are exact, so the image has the bytes of an uninterrupted
// run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/film.h"
#include "engine/job.h"

namespace rm::cluster {

// The job's identity: its compiled scene's bytes, its sample range and whether the films carry
// their auxiliary fields (a checkpoint of a PNG's render cannot finish an EXR).
uint64_t jobHash(const RenderJob& job, bool auxiliary = true);

std::string checkpointPath(const std::string& output);

class CheckpointWriter {
 public:
  // Starts a checkpoint for the job's tasks (replacing any file there); with `resumed`, keeps the
  // records already in a file that matches (appending to it). Throws io::FileError.
  // validBytes: of a resumed file, what loadCheckpoint found sound (a torn tail is cut off).
  CheckpointWriter(const std::string& path, uint64_t hash, const std::vector<schedule::Task>& tasks,
                   bool resumed, size_t validBytes = 0);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  // Appends a finished task's film.
  void record(int task, const FilmRegion& film);
  // The same from a result message's bytes (encodeResult), as a rank sent them.
  void recordEncoded(int task, const std::vector<uint8_t>& result);
  // The image is written: the checkpoint goes.
  void remove();

 private:
  std::string path_;
  int fd_ = -1;
};

struct LoadedCheckpoint {
  std::vector<schedule::Task> tasks;             // the job's whole task list
  std::vector<std::pair<int, FilmRegion>> done;  // finished tasks' films
  size_t ignoredBytes = 0;                       // a torn or corrupt tail
  bool damaged = false;   // the tail is a damaged record (not one cut short by a stopped run)
  size_t validBytes = 0;  // the sound part of the file
};

// The checkpoint at `path` for this job, or nullopt with `why` (none, another job, damaged head).
std::optional<LoadedCheckpoint> loadCheckpoint(const std::string& path, uint64_t hash,
                                               int imageWidth, int imageHeight, std::string* why);

}  // namespace rm::cluster
