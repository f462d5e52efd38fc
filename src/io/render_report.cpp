#include "io/render_report.h"

#include <cmath>
#include <cstdio>

#include "sdf/features.h"

namespace rm::io {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Row-major 4x4 matrices in OpenEXR's row-vector convention (p' = p M): camera space has x right,
// y up and z along the viewing direction; NDC has x, y in [-1, 1] across the image.
void cameraMatrices(const CompiledScene& s, float* worldToCamera, float* worldToNDC) {
  const Camera& c = s.camera;
  const Vec3f r = c.right, u = c.up, f = c.forward, p = c.position;
  const float m[16] = {r.x, u.x, f.x, 0, r.y,        u.y,        f.y,        0,
                       r.z, u.z, f.z, 0, -dot(p, r), -dot(p, u), -dot(p, f), 1};
  const float aspect = static_cast<float>(s.settings.width) / static_cast<float>(s.settings.height);
  const float sx = 1.0f / (c.tanHalfFov * aspect), sy = 1.0f / c.tanHalfFov;
  // Projection: x' = sx x, y' = sy y, w' = z (so x'/w' = sx x / z); z' = 1, a constant depth.
  const float proj[16] = {sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0};
  for (int i = 0; i < 16; ++i) worldToCamera[i] = m[i];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float v = 0;
      for (int k = 0; k < 4; ++k) v += m[4 * i + k] * proj[4 * k + j];
      worldToNDC[4 * i + j] = v;
    }
}

}  // namespace

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out.push_back('\\');
    if (static_cast<unsigned char>(ch) >= 0x20) out.push_back(ch);
  }
  return out;
}

std::string featureList(uint32_t features) {
  std::string out;
  for (const auto& f : kFeatureNames) {
    if (!(features & f.bit)) continue;
    if (!out.empty()) out.push_back(',');
    out.append(f.name);
  }
  return out.empty() ? "none" : out;
}

std::string statsJson(const RenderStats& s, const CompiledScene& scene, const std::string& extra) {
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
  if (s.adaptive.rounds > 0) {
    const AdaptiveSummary& a = s.adaptive;
    std::snprintf(buf, sizeof buf,
                  "  \"adaptive\": {\"noise\": %.6g, \"rounds\": %d, \"mean_spp\": %.4f, "
                  "\"min_spp\": %d, \"max_spp\": %d}",
                  static_cast<double>(a.noise), a.rounds, a.meanSamples, a.fewest, a.most);
    out.erase(out.size() - 3);  // "\n}\n"
    out += ",\n" + std::string(buf) + "\n}\n";
  }
  if (!extra.empty()) {
    out.erase(out.size() - 2);  // "\n}\n"
    out += ",\n  " + extra + "\n}\n";
  }
  return out;
}

namespace {

// ", adaptive noise N (mean M spp, fewest F, most X)" after adaptive sampling, else nothing.
std::string adaptiveNote(const AdaptiveSummary& a) {
  if (a.rounds == 0) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf, ", adaptive noise %g (mean %.2f spp, fewest %d, most %d)",
                static_cast<double>(a.noise), a.meanSamples, a.fewest, a.most);
  return buf;
}

}  // namespace

ImageOptions renderImageOptions(const CompiledScene& scene, const RenderStats& stats,
                                const std::string& sceneName, int frame,
                                const std::string& software) {
  const RenderSettings& s = scene.settings;
  ImageOptions image;
  image.display = displayOf(s);
  image.metadata = {
      {"software", software + " " RAYMARCH_VERSION},
      {"raymarch.scene", sceneName},
      {"raymarch.settings",
       std::to_string(s.width) + "x" + std::to_string(s.height) + ", spp " + std::to_string(s.spp) +
           ", seed " + std::to_string(s.seed) + ", exposure " + number(s.exposure) +
           (s.gamma == 0.0f ? std::string(", transfer sRGB") : ", gamma " + number(s.gamma)) +
           ", tone map " + (s.toneMap == ToneMap::Aces ? "aces" : "none") + ", sampler " +
           (s.sampler == Sampler::Sobol ? "sobol" : "random") + ", filter " +
           (s.filter == PixelFilter::Gaussian         ? "gaussian"
            : s.filter == PixelFilter::BlackmanHarris ? "blackman_harris"
                                                      : "box") +
           " " + number(s.filterRadius) + ", epsilon " + number(s.epsilon) +
           (s.epsilonMode == EpsilonMode::Pixel ? " (pixel footprints)" : " (scene units)") +
           ", max_steps " + std::to_string(s.maxSteps) + adaptiveNote(stats.adaptive) +
           ", backend " + stats.backend + ", features " + featureList(scene.program.features)},
      {"raymarch.camera",
       "position [" + number(scene.camera.position.x) + ", " + number(scene.camera.position.y) +
           ", " + number(scene.camera.position.z) + "], vertical fov " +
           number(2.0 * std::atan(scene.camera.tanHalfFov) * 180.0 / 3.14159265358979) +
           " degrees, aperture " + number(scene.camera.aperture) + ", focus distance " +
           number(scene.camera.focusDistance)},
      {"raymarch.channels",
       std::string("A: fraction of samples that hit; Z: distance to the first sample's hit "
                   "(the sky: 1e10, or +inf with --depth-sky inf); N: world-space normal; steps: "
                   "mean primary steps; iterations: fractal "
                   "iterations") +
           (s.passes ? "; diffuse, specular, ambient, reflection, emission, background, fog: light "
                       "passes that add up to R, G, B; shadow: direct light the shadows took "
                       "away; AO: occlusion factor; materialID: the first sample's material (1.. "
                       "in scene order, 0 default, -1 sky); trap: its orbit trap; P: its world "
                       "position"
                     : "")}};
  if (frame >= 0) image.metadata.push_back({"raymarch.frame", std::to_string(frame)});
  image.hasCamera = true;
  cameraMatrices(scene, image.worldToCamera, image.worldToNDC);
  return image;
}

}  // namespace rm::io
