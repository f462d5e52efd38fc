// Mandelbulber's main parameters as the scene's render, camera, lights, environment and material
// sections. The correspondences (docs/mandelbulber.md) follow Mandelbulber 2.20's renderer
// (Krzysztof Marczak, src/render_worker.cpp, src/fractparams.cpp): its field of view is
// 2 tan(half the vertical angle), its detail level the surface threshold in pixels (1 / epsilon),
// its light angles alpha and beta the azimuth and elevation of the light, relative to the camera
// unless main_light_position_relative is off.
#include "import/fract_scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "scene/palette.h"

namespace rm::fract {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
const std::vector<std::string> kPerspectives = {"three_point", "fish_eye", "equirectangular",
                                                "fish_eye_cut"};

double srgbToLinear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

Vec3d linear(const Vec3d& c) {
  return Vec3d(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
}

Vec3d normalised(const Vec3d& v) {
  const double l = std::sqrt(dot(v, v));
  return l > 0.0 ? v * (1.0 / l) : Vec3d(0.0, 0.0, 1.0);
}

Vec3d crossd(const Vec3d& a, const Vec3d& b) {
  return Vec3d(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

// The camera's frame: forward, right, up (Mandelbulber's base vectors y, x, z).
struct Frame {
  Vec3d position, target, forward, right, up;
};

Frame cameraFrame(SectionValues& m) {
  Frame f;
  f.position = m.vec3("camera", Vec3d(3.0, -6.0, 2.0));
  if (m.has("target")) {
    f.target = m.vec3("target", Vec3d(0.0));
  } else {
    // From the rotation (yaw about z, pitch about x, degrees) and the distance to the target.
    const Vec3d r = m.vec3("camera_rotation", Vec3d(26.565, -16.60154, 0.0)) * kDeg;
    const double d = m.number("camera_distance_to_target", 7.0);
    const Vec3d dir(-std::sin(r.x) * std::cos(r.y), std::cos(r.x) * std::cos(r.y), std::sin(r.y));
    f.target = f.position + dir * d;
  }
  const Vec3d towards = f.target - f.position;
  const double scale = std::max(1.0, std::sqrt(dot(f.position, f.position)));
  // On the camera (or too near for single precision): along +y turned by the rotation.
  if (dot(towards, towards) < 1e-10 * scale * scale) {
    const Vec3d r = m.vec3("camera_rotation", Vec3d(26.565, -16.60154, 0.0)) * kDeg;
    f.target = f.position +
               Vec3d(-std::sin(r.x) * std::cos(r.y), std::cos(r.x) * std::cos(r.y), std::sin(r.y));
  }
  f.forward = normalised(f.target - f.position);
  Vec3d top = m.vec3("camera_top", Vec3d(-0.1277753, 0.2555506, 0.958314));
  if (std::fabs(dot(normalised(top), f.forward)) > 0.9999) top = Vec3d(0.0, 0.0, 1.0);
  f.right = normalised(crossd(f.forward, top));
  f.up = crossd(f.right, f.forward);
  m.skip("camera_rotation");
  m.skip("camera_distance_to_target");
  return f;
}

}  // namespace

std::string colourText(const Vec3d& c) {
  const Vec3d l = linear(c);
  return vec(
      Vec3d(std::round(l.x * 1e5) / 1e5, std::round(l.y * 1e5) / 1e5, std::round(l.z * 1e5) / 1e5));
}

void SceneWriter::entry(int indent, const std::string& key, const std::string& value,
                        SectionValues& from, const std::string& fractKey) {
  std::string t(static_cast<size_t>(indent), ' ');
  t += key + ": " + value;
  if (!fractKey.empty()) t += "  # " + fractKey;
  line(t, fractKey.empty() ? 0 : from.line(fractKey));
}

void writeRender(SectionValues& m, SceneWriter& out) {
  out.line("render:");
  out.entry(2, "width", std::to_string(m.integer("image_width", 800)), m, "image_width");
  out.entry(2, "height", std::to_string(m.integer("image_height", 600)), m, "image_height");
  const bool aa = m.flag("antialiasing_enabled", false);
  const int aaSize = m.integer("antialiasing_size", 2);
  m.skip("antialiasing_ocl_depth");
  m.skip("antialiasing_adaptive");
  out.entry(2, "spp", std::to_string(aa ? std::clamp(aaSize * aaSize, 1, 4096) : 1), m,
            aa ? "antialiasing_size" : "");
  const double detail = m.number("detail_level", 1.0);
  const bool constant = m.flag("constant_DE_threshold", false);
  const int perspective = m.choice("perspective_type", kPerspectives, 0);
  if (constant) {
    out.line("  epsilon_mode: absolute", m.line("constant_DE_threshold"));
    out.entry(2, "epsilon", num(std::max(1e-9, m.number("DE_thresh", 0.01))), m, "DE_thresh");
  } else {
    if (!(detail > 0.0)) m.approximate("detail_level", "must be above 0: 1 used");
    // Mandelbulber widens the threshold by pi for its all-round projections.
    const double eps = (detail > 0.0 ? 1.0 / detail : 1.0) * (perspective != 0 ? kPi : 1.0);
    out.entry(2, "epsilon", num(eps), m, "detail_level");
    m.skip("DE_thresh");
  }
  double factor = m.number("DE_factor", 1.0);
  if (!(factor > 0.0) || factor > 1.0) {
    m.approximate("DE_factor", "raymarch's step factor is above 0 and at most 1: " +
                                   num(std::clamp(factor, 0.01, 1.0)) + " used");
    factor = std::clamp(factor, 0.01, 1.0);
  }
  out.entry(2, "step_factor", num(factor), m, "DE_factor");
  // "Stop at maximum iteration": Mandelbulber's surface is then where the orbit stops escaping.
  if (m.flag("iteration_threshold_mode", false))
    m.ignore("iteration_threshold_mode",
             "the surface is drawn where the distance estimate falls below the threshold, not "
             "where the orbit stops escaping within the iterations");
  out.entry(2, "max_distance", num(std::max(1e-3, m.number("view_distance_max", 50.0))), m,
            "view_distance_max");
  m.skip("view_distance_min");
  // Mandelbulber marches up to 10000 steps; near thin structure a ray needs many.
  out.line("  max_steps: 2000");
  const double gamma = m.number("gamma", 1.0);
  if (gamma != 1.0) m.approximate("gamma", "raymarch's output curve (sRGB) is kept");
  const double brightness = m.number("brightness", 1.0);
  if (brightness > 0.0 && brightness != 1.0)
    out.entry(2, "exposure", num(brightness), m, "brightness");
  if (m.has("contrast") && m.number("contrast", 1.0) != 1.0) m.approximate("contrast", "left at 1");
  if (m.flag("hdr", false)) m.skip("hdr");
}

void writeCamera(SectionValues& m, SceneWriter& out) {
  const Frame f = cameraFrame(m);
  const int perspective = m.choice("perspective_type", kPerspectives, 0);
  double fov = m.number("fov", 1.0);
  out.line("camera:");
  out.entry(2, "position", vec(f.position), m, "camera");
  out.entry(2, "target", vec(f.target), m, m.has("target") ? "target" : "camera_rotation");
  out.entry(2, "up",
            vec(Vec3d(std::round(f.up.x * 1e9) / 1e9, std::round(f.up.y * 1e9) / 1e9,
                      std::round(f.up.z * 1e9) / 1e9)),
            m, "camera_top");
  if (perspective != 0) {
    m.approximate("perspective_type",
                  "fish-eye and equirectangular projections are drawn as a perspective view");
    fov = std::min(fov, 3.0);
  }
  // Mandelbulber's fov spans the image's height at distance 1.
  const double degrees = std::clamp(2.0 * std::atan(fov / 2.0) / kDeg, 0.1, 179.0);
  out.entry(2, "fov", num(std::round(degrees * 1e6) / 1e6), m, "fov");
  // Mandelbulber's old coordinate system draws the picture's rows from the bottom up.
  if (m.flag("legacy_coordinate_system", false))
    out.entry(2, "flip_vertical", "true", m, "legacy_coordinate_system");
  if (m.flag("DOF_enabled", false)) {
    const double focus = m.number("DOF_focus", 6.0);
    out.entry(2, "focus_distance", num(std::max(1e-6, focus)), m, "DOF_focus");
    m.approximate("DOF_radius", "the lens is set from the blur radius by eye, not exactly");
    const double radius = m.number("DOF_radius", 10.0);
    out.entry(2, "aperture", num(std::clamp(radius * 1e-3 * focus, 0.0, 1e3)), m, "DOF_radius");
  }
  // Mandelbulber draws a stereo pair side by side (or as an anaglyph); raymarch draws one eye.
  if (m.flag("stereo_enabled", false))
    m.ignore("stereo_enabled", "one view is drawn, not the stereo pair");
}

void writeLights(SectionValues& m, SceneWriter& out) {
  out.line("lights:");
  bool any = false;
  const bool shadows = m.flag("shadows_enabled", true);
  const double cone = m.number("shadows_cone_angle", 1.0);
  const std::string shadowText = !shadows ? "none" : cone > 0.05 ? "soft" : "hard";
  // Mandelbulber's "penetrating lights" (on by default): the main light's shadow ray goes as far
  // as the point's distance from the camera times fov (times pi for its fish-eye views), and a
  // blocker shades less the further along that way it is.
  const bool penetrating = shadows && m.flag("penetrating_lights", true);
  const double reach =
      m.number("fov", 1.0) * (m.choice("perspective_type", kPerspectives, 0) != 0 ? kPi : 1.0);
  if (m.flag("main_light_enable", true)) {
    const double a = m.number("main_light_alpha", -45.0) * kDeg;
    const double b = m.number("main_light_beta", 45.0) * kDeg;
    Vec3d d(std::cos(a - 0.5 * kPi) * std::cos(b), std::sin(a - 0.5 * kPi) * std::cos(b),
            std::sin(b));
    if (m.flag("main_light_position_relative", true)) {
      SectionValues& cam = m;
      const Frame f = cameraFrame(cam);
      d = f.right * d.x + f.forward * d.y + f.up * d.z;
    }
    d = normalised(d);
    const double intensity = m.number("main_light_intensity", 1.0);
    out.line("  - type: directional", m.line("main_light_enable"));
    out.entry(4, "direction",
              vec(Vec3d(std::round(d.x * 1e6) / 1e6, std::round(d.y * 1e6) / 1e6,
                        std::round(d.z * 1e6) / 1e6)),
              m, "main_light_alpha");
    out.entry(4, "color", colourText(m.colour("main_light_colour", Vec3d(1.0))), m,
              "main_light_colour");
    out.entry(4, "intensity", num(std::clamp(intensity, 0.0, 1e6)), m, "main_light_intensity");
    out.entry(4, "shadows", shadowText, m, "shadows_enabled");
    if (shadowText == "soft")
      out.entry(4, "softness", num(std::clamp(1.0 / std::tan(cone * kDeg), 0.5, 1e4)), m,
                "shadows_cone_angle");
    if (penetrating)
      out.entry(4, "reach", num(std::clamp(reach, 1e-3, 1e6)), m,
                m.has("penetrating_lights") ? "penetrating_lights" : "fov");
    any = true;
  }
  for (int k = 1; k <= 4; ++k) {
    const std::string n = std::to_string(k);
    if (!m.flag("aux_light_enabled_" + n, false)) {
      for (const char* key : {"aux_light_position_", "aux_light_colour_", "aux_light_intensity_",
                              "aux_light_volumetric_enabled_", "aux_light_volumetric_intensity_"})
        m.skip(key + n);
      continue;
    }
    const Vec3d p = m.vec3("aux_light_position_" + n, Vec3d(3.0, -3.0, 3.0));
    // Mandelbulber's auxiliary light falls off as intensity / distance^2 too, on its own scale.
    const double intensity = m.number("aux_light_intensity_" + n, 1.3);
    out.line("  - type: point", m.line("aux_light_enabled_" + n));
    out.entry(4, "position", vec(p), m, "aux_light_position_" + n);
    out.entry(4, "color", colourText(m.colour("aux_light_colour_" + n, Vec3d(0.7, 0.82, 0.91))), m,
              "aux_light_colour_" + n);
    out.entry(4, "intensity", num(std::clamp(intensity, 0.0, 1e6)), m, "aux_light_intensity_" + n);
    out.entry(4, "shadows", shadows ? "hard" : "none", m, "shadows_enabled");
    m.approximate("aux_light_intensity_" + n, "a point light's brightness is matched by eye");
    if (penetrating)
      m.approximate("aux_light_enabled_" + n,
                    "its shadows are whole (Mandelbulber's penetrating lights fade them toward "
                    "the light)");
    if (m.flag("aux_light_volumetric_enabled_" + n, false))
      m.ignore("aux_light_volumetric_enabled_" + n, "volumetric light is not drawn");
    m.skip("aux_light_volumetric_intensity_" + n);
    any = true;
  }
  if (!any) out.line("    []");
  m.skip("penetrating_lights");  // (the main light's reach)
  m.skip("main_light_visibility");
  m.skip("main_light_visibility_size");
  if (m.flag("main_light_volumetric_enabled", false))
    m.ignore("main_light_volumetric_enabled", "volumetric light is not drawn");
  m.skip("main_light_volumetric_intensity");
}

void writeEnvironment(SectionValues& m, SceneWriter& out) {
  out.line("environment:");
  const Vec3d top = m.colour("background_color_1", Vec3d(0.0, 0.584, 1.0));
  const Vec3d middle = m.colour("background_color_2", Vec3d(1.0));
  const Vec3d bottom = m.colour("background_color_3", Vec3d(0.0, 0.153, 0.0076));
  const bool three = m.flag("background_3_colors_enable", true);
  out.entry(2, "zenith", colourText(top), m, "background_color_1");
  out.entry(2, "horizon", colourText(middle), m, "background_color_2");
  out.entry(2, "ground", colourText(three ? bottom : middle), m,
            three ? "background_color_3" : "background_color_2");
  if (m.flag("textured_background", false))
    m.ignore("textured_background", "the background image is not loaded; the colours are used");
  m.skip("file_background");
  m.skip("background_brightness");
  const Vec3d aoColour = m.colour("ambient_occlusion_color", Vec3d(1.0));
  const double ao = m.number("ambient_occlusion", 1.0);
  const Vec3d amb = linear(aoColour) * (0.25 * std::clamp(ao, 0.0, 10.0));
  out.entry(2, "ambient",
            vec(Vec3d(std::round(amb.x * 1e5) / 1e5, std::round(amb.y * 1e5) / 1e5,
                      std::round(amb.z * 1e5) / 1e5)),
            m, "ambient_occlusion");
  if (m.flag("ambient_occlusion_enabled", false)) {
    out.line("  ambient_occlusion:", m.line("ambient_occlusion_enabled"));
    out.entry(4, "strength", num(std::clamp(ao, 0.0, 10.0)), m, "ambient_occlusion");
    const int quality = m.integer("ambient_occlusion_quality", 4);
    out.entry(4, "samples", std::to_string(std::clamp(quality + 2, 2, 16)), m,
              "ambient_occlusion_quality");
    m.approximate("ambient_occlusion_mode", "raymarch's own occlusion is used");
  } else {
    m.skip("ambient_occlusion_quality");
    m.skip("ambient_occlusion_mode");
  }
  m.skip("ambient_occlusion_fast_tune");
  if (m.flag("basic_fog_enabled", false)) {
    const double visibility = m.number("basic_fog_visibility", 20.0);
    out.line("  fog:", m.line("basic_fog_enabled"));
    out.entry(4, "density", num(1.0 / std::max(1e-6, visibility)), m, "basic_fog_visibility");
    out.entry(4, "color", colourText(m.colour("basic_fog_color", Vec3d(0.906, 0.934, 1.0))), m,
              "basic_fog_color");
    m.approximate("basic_fog_visibility", "the density is 1 / visibility");
  } else {
    m.skip("basic_fog_visibility");
    m.skip("basic_fog_color");
  }
  if (m.flag("glow_enabled", true) && m.number("glow_intensity", 0.2) > 0.0) {
    out.line("  glow:", m.line("glow_enabled"));
    out.entry(4, "intensity", num(std::clamp(m.number("glow_intensity", 0.2), 0.0, 1e6)), m,
              "glow_intensity");
    out.entry(4, "color", colourText(m.colour("glow_color_1", Vec3d(0.627, 0.682, 0.755))), m,
              "glow_color_1");
    out.entry(4, "core_color", colourText(m.colour("glow_color_2", Vec3d(0.873, 0.93, 0.952))), m,
              "glow_color_2");
    m.approximate("glow_intensity", "raymarch's glow counts its steps differently");
  } else {
    m.skip("glow_intensity");
    m.skip("glow_color_1");
    m.skip("glow_color_2");
  }
  for (const char* key : {"volumetric_fog_enabled", "iteration_fog_enable", "fake_lights_enabled",
                          "env_mapping_enable", "raytraced_reflections", "DOF_monte_carlo"})
    if (m.flag(key, false)) m.ignore(key, "not drawn by the importer");
}

void writeMaterial(SectionValues& m, SceneWriter& out) {
  out.line("materials:");
  // The surface palette: a plain list of colours (files before 2.19), or 2.19's gradient of
  // "position colour" pairs, whose speed and offset 2.19 rescaled by the number of colours.
  std::string palette = m.text("mat1_surface_color_palette", "");
  std::string paletteKey = "mat1_surface_color_palette";
  double speed = m.number("mat1_coloring_speed", 1.0);
  double offset = m.number("mat1_coloring_palette_offset", 0.0);
  if (palette.empty()) {
    // A file with neither is coloured by Mandelbulber 2.20's default gradient.
    paletteKey = "mat1_surface_color_gradient";
    std::istringstream in(m.text(paletteKey,
                                 "0 fd6029 1000 698403 2000 fff59b 3000 f5bd22 4000 0b5e87 5000 "
                                 "c68876 6000 a51c64 7000 3b9fee 8000 d4ffd4 9000 aba53c"));
    std::string position, colour;
    int n = 0;
    while (in >> position >> colour) palette += colour + " ", ++n;
    speed = speed * n / 10.0;
    offset = offset * n;
  }
  const bool coloured = m.flag("mat1_use_colors_from_palette", true);
  bool done = false;
  std::string paletteKeys;
  if (coloured && !palette.empty()) {
    try {
      paletteKeys = mandelbulberPaletteYaml(palette, speed, offset, true);
      done = true;
    } catch (const std::invalid_argument& e) {
      m.approximate(paletteKey, std::string("left out: ") + e.what());
    }
    if (m.has(paletteKey))
      m.approximate(paletteKey,
                    "the colour index is the orbit trap (Mandelbulber's colouring "
                    "algorithm aside)");
  }
  m.skip("mat1_coloring_speed");
  m.skip("mat1_coloring_palette_offset");
  m.skip("mat1_coloring_palette_size");
  m.skip("mat1_coloring_random_seed");
  const double specular =
      std::clamp(m.number("mat1_specular", m.number("specular", 5.0)) / 10.0, 0.0, 1.0);
  if (done) {  // one line: the palette's keys and the specular
    out.line("  surface: {" + paletteKeys + ", specular: " + num(specular) + "}  # " +
                 (m.has(paletteKey) ? paletteKey : "Mandelbulber's default gradient"),
             m.line(paletteKey));
    return;
  }
  out.line("  surface:");
  const Vec3d c = m.colour("mat1_surface_color", Vec3d(0.8));
  out.entry(4, "color", colourText(c), m, "mat1_surface_color");
  out.entry(4, "specular", num(specular), m, m.has("mat1_specular") ? "mat1_specular" : "specular");
}

}  // namespace rm::fract
