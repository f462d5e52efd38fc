#include "cli/stats_output.h"

#include <cstdio>

#include "sdf/features.h"

namespace rm::cli {

std::string featureList(uint32_t features) {
  std::string out;
  for (const auto& f : kFeatureNames) {
    if (!(features & f.bit)) continue;
    if (!out.empty()) out.push_back(',');
    out.append(f.name);
  }
  return out.empty() ? "none" : out;
}

namespace {

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out.push_back('\\');
    if (static_cast<unsigned char>(ch) >= 0x20) out.push_back(ch);
  }
  return out;
}

}  // namespace

std::string statsJson(const RenderStats& s, const CompiledScene& scene,
                      const std::vector<cluster::RankStats>& ranks) {
  const RayCounters& c = s.counters;
  const RenderSettings& r = scene.settings;
  const double pixels = static_cast<double>(r.width) * r.height;
  auto u = [](uint64_t v) { return static_cast<unsigned long long>(v); };
  char buf[2048];
  std::snprintf(
      buf, sizeof buf,
      "{\n  \"render_seconds\": %.6f,\n  \"backend\": \"%s\",\n  \"threads\": %d,\n"
      "  \"width\": %d,\n  \"height\": %d,\n  \"spp\": %d,\n  \"pixels\": %.0f,\n"
      "  \"decompose_seconds\": %.6f,\n  \"tasks\": %zu,\n  \"pixels_per_second\": %.1f,\n"
      "  \"primary_rays\": %llu,\n  \"shadow_rays\": %llu,\n  \"reflection_rays\": %llu,\n"
      "  \"de_evaluations\": {\n"
      "    \"total\": %llu,\n    \"primary\": %llu,\n    \"shadow\": %llu,\n"
      "    \"normal\": %llu,\n    \"ambient_occlusion\": %llu,\n    \"reflection\": %llu\n  },\n"
      "  \"steps_per_pixel\": %.3f,\n  \"non_finite_samples\": %llu,\n"
      "  \"lane_utilization\": %.4f,\n  \"simd_width\": %d,\n  \"features\": \"%s\",\n"
      "  \"device\": \"%s\",\n  \"device_seconds\": %.6f,\n  \"kernel_seconds\": %.6f\n}\n",
      s.seconds, s.backend.c_str(), s.threads, r.width, r.height, r.spp, pixels, s.decomposeSeconds,
      s.tasks.size(), pixels / s.seconds, u(c.primaryRays), u(c.shadowRays), u(c.bounceRays),
      u(c.evaluations()), u(c.primaryEvals), u(c.shadowEvals), u(c.normalEvals), u(c.aoEvals),
      u(c.bounceEvals), static_cast<double>(c.primaryEvals) / pixels, u(c.nonFinite),
      s.laneUtilization(), s.laneWidth, featureList(scene.program.features).c_str(),
      jsonEscape(s.device).c_str(), s.deviceSeconds, s.kernelSeconds);
  std::string out = buf;
  if (!ranks.empty()) {
    // Before the closing brace: "ranks": [{...}, ...].
    out.erase(out.size() - 2);
    out += ",\n  \"ranks\": [";
    for (size_t i = 0; i < ranks.size(); ++i) {
      const cluster::RankStats& r = ranks[i];
      char line[512];
      std::snprintf(
          line, sizeof line,
          "%s\n    {\"rank\": %d, \"host\": \"%s\", \"tasks\": %d, \"busy_seconds\": %.6f, "
          "\"bytes_sent\": %llu, \"messages_sent\": %llu, \"bytes_received\": %llu, "
          "\"messages_received\": %llu}",
          i ? "," : "", r.rank, jsonEscape(r.host).c_str(), r.tasks, r.busySeconds,
          static_cast<unsigned long long>(r.bytesSent),
          static_cast<unsigned long long>(r.messagesSent),
          static_cast<unsigned long long>(r.bytesReceived),
          static_cast<unsigned long long>(r.messagesReceived));
      out += line;
    }
    out += "\n  ]\n}\n";
  }
  return out;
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
  const std::string lanes = gpu               ? "warps of " + std::to_string(s.laneWidth)
                            : s.laneWidth > 1 ? "SIMD lane groups of " + std::to_string(s.laneWidth)
                                              : "scalar";
  std::fprintf(
      stderr,
      "render time      %.3f s on %d %s (%s)\n"
      "pixels           %.0f (%d x %d, %d spp)  %.3f Mpixel/s\n"
      "rays             %llu primary, %llu shadow, %llu reflection\n"
      "DE evaluations   %.4g total (%.4g/s): %.4g primary, %.4g shadow, %.4g normal, "
      "%.4g occlusion, %.4g reflection\n"
      "steps per pixel  %.2f\n"
      "lane utilisation %.1f%% (%s)\n",
      s.seconds, s.threads, s.workerKind.c_str(), s.backend.c_str(), pixels, r.width, r.height,
      r.spp, pixels / s.seconds / 1e6, static_cast<unsigned long long>(c.primaryRays),
      static_cast<unsigned long long>(c.shadowRays), static_cast<unsigned long long>(c.bounceRays),
      total, total / s.seconds, static_cast<double>(c.primaryEvals),
      static_cast<double>(c.shadowEvals), static_cast<double>(c.normalEvals),
      static_cast<double>(c.aoEvals), static_cast<double>(c.bounceEvals),
      static_cast<double>(c.primaryEvals) / pixels, 100.0 * s.laneUtilization(), lanes.c_str());
  if (gpu)
    std::fprintf(stderr, "device           %s: %.4f s on the device, kernels %.4f s\n",
                 s.device.c_str(), s.deviceSeconds, s.kernelSeconds);
  if (c.nonFinite)
    std::fprintf(stderr, "warning          %llu samples were not finite and were set to black\n",
                 static_cast<unsigned long long>(c.nonFinite));
}

}  // namespace rm::cli
