// Videos from numbered PNG frames, encoded by ffmpeg (the Debian package `ffmpeg`) when it is
// installed: .mp4 (H.264), .webm (VP9) or .gif (with a palette made from the frames). The video is
// written like every other file (writeAtomically): complete or not at all.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rm::io {

enum class VideoFormat { Mp4, Webm, Gif };

// By extension (.mp4, .webm, .gif; any case); nullopt for others.
std::optional<VideoFormat> videoFormatOf(const std::string& path);

// The ffmpeg on PATH (or in RAYMARCH_FFMPEG), or nullopt when there is none.
std::optional<std::string> findFfmpeg();

// Throws FileError: an unknown extension, or no ffmpeg ("... install it with apt-get install
// ffmpeg ..."); then the path's checks as for any output.
void checkVideoOutput(const std::string& path);

// Encodes the PNG files, in order, at fps frames a second. Throws FileError with ffmpeg's own
// message when it fails, Interrupted when `cancel` is raised (ffmpeg is stopped).
// `progress(sent, total)` is called as each frame has gone to ffmpeg.
void writeVideo(const std::string& path, const std::vector<std::string>& pngFrames, double fps,
                const std::atomic<bool>* cancel = nullptr,
                const std::function<void(size_t, size_t)>& progress = {});

}  // namespace rm::io
