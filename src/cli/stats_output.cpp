#include "cli/stats_output.h"

#include <cstdio>

#include "io/render_report.h"

namespace rm::cli {

std::string statsJson(const RenderStats& s, const CompiledScene& scene,
                      const std::vector<cluster::RankStats>& ranks) {
  if (ranks.empty()) return io::statsJson(s, scene);
  std::string json = "\"ranks\": [";
  for (size_t i = 0; i < ranks.size(); ++i) {
    const cluster::RankStats& r = ranks[i];
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s\n    {\"rank\": %d, \"host\": \"%s\", \"tasks\": %d, \"busy_seconds\": %.6f, "
                  "\"bytes_sent\": %llu, \"messages_sent\": %llu, \"bytes_received\": %llu, "
                  "\"messages_received\": %llu}",
                  i ? "," : "", r.rank, io::jsonEscape(r.host).c_str(), r.tasks, r.busySeconds,
                  static_cast<unsigned long long>(r.bytesSent),
                  static_cast<unsigned long long>(r.messagesSent),
                  static_cast<unsigned long long>(r.bytesReceived),
                  static_cast<unsigned long long>(r.messagesReceived));
    json += line;
  }
  return io::statsJson(s, scene, json + "\n  ]");
}

void printRankStats(const std::vector<cluster::RankStats>& ranks) {
  for (const cluster::RankStats& r : ranks)
    std::fprintf(stderr,
                 "rank %-3d         %s: %d tasks, %.3f s busy, sent %llu bytes in %llu messages, "
                 "received %llu bytes in %llu\n",
                 r.rank, r.host.c_str(), r.tasks, r.busySeconds,
                 static_cast<unsigned long long>(r.bytesSent),
                 static_cast<unsigned long long>(r.messagesSent),
                 static_cast<unsigned long long>(r.bytesReceived),
                 static_cast<unsigned long long>(r.messagesReceived));
}

std::string frameStatsJsonLine(const FrameStats& f, const CompiledScene& scene) {
  std::string body = statsJson(f.render, scene);
  std::string compact;
  for (size_t i = 0; i < body.size(); ++i) {
    if (body[i] == '\n') {
      while (i + 1 < body.size() && body[i + 1] == ' ') ++i;
      continue;
    }
    compact += body[i];
  }
  char head[512];
  std::snprintf(head, sizeof head,
                "{\"frame\": %d, \"time\": %.6f, \"prepare_seconds\": %.6f, "
                "\"prepare_overlap_seconds\": %.6f, \"wait_seconds\": %.6f, \"costs_from\": %d, "
                "\"in_flight\": %d, ",
                f.frame, f.time, f.prepareSeconds, f.overlapSeconds, f.waitSeconds, f.costsFrom,
                f.inFlight);
  return head + compact.substr(1) + "\n";
}

void printStats(const RenderStats& s, const CompiledScene& scene) {
  const RayCounters& c = s.counters;
  const RenderSettings& r = scene.settings;
  const double pixels = static_cast<double>(r.width) * r.height;
  const double total = static_cast<double>(c.evaluations());
  const bool gpu = !s.device.empty();
  const std::string lanes = gpu ? "warps of " + std::to_string(s.laneWidth)
                            : s.laneWidth > 1
                                ? std::to_string(s.laneWidth) + " pixels traced together"
                                : "one pixel at a time";
  std::fprintf(
      stderr,
      "render time      %.3f s on %d %s (%s)\n"
      "pixels           %.0f (%d x %d, %d spp)  %.3f Mpixel/s\n"
      "rays             %llu primary, %llu shadow, %llu reflection\n"
      "DE evaluations   %.4g total (%.4g/s): %.4g primary, %.4g shadow, %.4g normal, "
      "%.4g occlusion, %.4g reflection\n"
      "steps per pixel  %.2f\n"
      "SIMD lanes busy  %.1f%% (%s)\n",
      s.seconds, s.threads, s.workerKind.c_str(), s.backend.c_str(), pixels, r.width, r.height,
      r.spp, pixels / s.seconds / 1e6, static_cast<unsigned long long>(c.primaryRays),
      static_cast<unsigned long long>(c.shadowRays), static_cast<unsigned long long>(c.bounceRays),
      total, total / s.seconds, static_cast<double>(c.primaryEvals),
      static_cast<double>(c.shadowEvals), static_cast<double>(c.normalEvals),
      static_cast<double>(c.aoEvals), static_cast<double>(c.bounceEvals),
      static_cast<double>(c.primaryEvals) / pixels, 100.0 * s.laneUtilization(), lanes.c_str());
  if (s.adaptive.rounds > 0)
    std::fprintf(stderr,
                 "adaptive         %.2f samples per pixel on average (fewest %d, most %d), %d "
                 "rounds, noise target %g\n",
                 s.adaptive.meanSamples, s.adaptive.fewest, s.adaptive.most, s.adaptive.rounds,
                 static_cast<double>(s.adaptive.noise));
  if (gpu)
    std::fprintf(stderr, "device           %s: %.4f s on the device, kernels %.4f s\n",
                 s.device.c_str(), s.deviceSeconds, s.kernelSeconds);
  if (c.nonFinite)
    std::fprintf(stderr, "warning          %llu samples were not finite and were set to black\n",
                 static_cast<unsigned long long>(c.nonFinite));
}

}  // namespace rm::cli
