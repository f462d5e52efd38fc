// The parsed scene: a tree of distance-field nodes plus camera, lights, environment and render
// settings, as read from a scene file. compileScene() turns it into the flat CompiledScene backends
// use.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "anim/animation.h"
#include "assets/environment_map.h"
#include "render/compiled_scene.h"

namespace rm {

// A bad scene: the message names file, line and column (1-based) and what was expected.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, int line, int column, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_, column_;
};

struct SceneNode {
  enum class Kind { Shape, Combination };
  Kind kind = Kind::Shape;
  Op op = Op::Sphere;         // the shape, or Union/Intersection/Subtraction
  std::vector<float> params;  // shape parameters in ParamSpec order
  // Shapes whose parameters are more than numbers (an iteration program's steps): floats the
  // parser encodes, which the compiler puts at the start of the shape's extras.
  std::vector<float> extra;
  float blend = 0.0f;  // combinations: smooth blend radius (0 = sharp)
  std::vector<SceneNode> children;
  // Modifiers, applied to the point outermost first: translate, rotate, scale, mirror, repeat.
  std::optional<Vec3f> translate;
  std::optional<std::array<float, 9>> rotate;  // the object's rotation, row-major
  std::optional<float> scale;
  std::optional<std::array<float, 3>> mirror;  // 1 per mirrored axis
  std::optional<std::array<float, 6>> repeat;  // period.xyz, limit.xyz (-1 = unbounded)
  // Shaping operators (sdf/operators.h), applied to the point after the above (innermost last):
  // scale per axis (instead of `scale`), circular array, twist, bend, elongation.
  std::optional<std::array<float, 3>> scaleAxes;
  std::optional<int> circularArray;  // copies around z
  std::optional<float> twist;        // degrees per unit of z
  std::optional<float> bend;         // degrees per unit of x
  std::optional<std::array<float, 3>> elongate;
  std::optional<float> revolve;  // a flat shape spun about z, its origin this far out
  std::optional<float> extrude;  // a flat shape's prism cut to this thickness (centred)
  // And to the node's distance, in its own frame: grown (shrunk) by `offset`, then hollowed to a
  // shell of thickness `shell`.
  std::optional<float> offset;
  std::optional<float> shell;
  float amount = 0.5f;  // mix: the second child's weight
  int material = -1;    // -1: inherit from the parent
  int line = 0, column = 0;
};

struct CameraSpec {
  Vec3f position{0.0f, -4.0f, 0.0f};
  Vec3f forward{0.0f, 1.0f, 0.0f};  // unit
  Vec3f up{0.0f, 0.0f, 1.0f};
  float fovDegrees = 45.0f;
  float aperture = 0.0f;
  float focusDistance = 4.0f;
  bool fromDirection = false;      // given as `direction` (else by `target`, or the default)
  bool flipVertical = false;       // the picture mirrored top to bottom (`flip_vertical`)
  Vec3f target{0.0f, 0.0f, 0.0f};  // the point looked at (with `direction`: 1 unit ahead)
};

struct Scene {
  std::string file;  // where it was read from, for messages
  RenderSettings settings{};
  CameraSpec camera;
  std::vector<Light> lights;
  Environment env{};
  // environment.map: the map whose texels env.mapAsset names once compiled.
  std::shared_ptr<const assets::EnvironmentMap> environmentMap;
  float fogSun = 0.0f;  // environment.fog.sun: the first directional light's share in the fog
  std::vector<Material> materials;  // materials[0] is the default material
  // The stops of the materials' palettes, each palette's together (Material::paletteStart).
  std::vector<PaletteStop> paletteStops;
  SceneNode root;
  std::optional<anim::Animation> animation;  // the `animation` section, if any
  // For a scene imported from a Mandelbulber file: what the import left out or approximated, a
  // line each ("FILE:LINE: KEY: ..."), for the command line to print.
  std::vector<std::string> importNotes;
  // The origins (SceneEdit::origin) of the edits whose values were read as integers.
  std::vector<std::string> integerOrigins;
};

// A change to a scene's YAML before it is read (raymarch render --set KEY=VALUE): the value, itself
// YAML (`30`, `[0, 1, 2]`, `{radius: 2}`), replaces or adds the key at a path of map keys and list
// indices, `camera.fov`, `lights[0].intensity`, `object.union[1].sphere.radius`. The edited scene
// is read by the same rules as a file; an error in an edited value names `origin` (for example
// "--set camera.fov=abc") instead of a file position.
struct SceneEdit {
  std::string key;
  std::string value;
  std::string origin;
};

// Throws SceneError. `file` names the source in messages. A Mandelbulber settings file (named
// .fract, or starting as one) is imported first (src/import/fract_import.h).
Scene parseScene(const std::string& text, const std::string& file,
                 const std::vector<SceneEdit>& edits = {});
// path "-" reads standard input (named "<stdin>" in messages).
Scene loadScene(const std::string& path, const std::vector<SceneEdit>& edits = {});
// The built-in default scene (the 2016 RAYMARCHING proposal's Mandelbulb,
// examples/mandelbulb.yaml).
Scene defaultScene(const std::vector<SceneEdit>& edits = {});

// Throws SceneError when the scene does not fit the program's fixed capacity.
std::unique_ptr<CompiledScene> compileScene(const Scene& scene);

// Default values of the scene format, shared by the parser and the documentation tests.
RenderSettings defaultRenderSettings();
Environment defaultEnvironment();
Material defaultMaterial();

}  // namespace rm
