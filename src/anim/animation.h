// An animation, as read from a scene file's `animation` section: how many frames at what rate,
// tracks that change scene values by their key paths (the paths `--set` takes), and an optional
// camera move. Plain data; interpolate.h evaluates tracks, src/animator/animator.h turns a frame
// into the scene edits that make that frame's scene.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rm::anim {

using Vec3d = std::array<double, 3>;

enum class Interpolation {
  Step,         // the value of the latest key
  Linear,       // straight lines between keys
  CatmullRom,   // a uniform Catmull-Rom spline through the keys
  Centripetal,  // a centripetal Catmull-Rom spline (alpha 1/2: no cusps or loops)
  Slerp,        // rotations and directions: along great circles, key to key
  Squad,        // rotations: a smooth spline of quaternions (spherical quadrangle)
};

// Easing of the track's time between its first and last key.
enum class Ease { None, In, Out, InOut };

// What a track's values are.
enum class ValueKind {
  Number,     // one number
  Vector,     // a list of numbers, interpolated component by component
  Rotation,   // a node's `rotate` ([x, y, z] degrees or {axis, angle}), as a unit quaternion
  Direction,  // a 3-vector interpolated as a direction (slerp): its length is dropped
};

struct Keyframe {
  double frame = 0.0;         // keys given as times are converted with the animation's fps
  std::vector<double> value;  // Rotation: the quaternion w, x, y, z
  int line = 0, column = 0;
};

struct Track {
  std::string key;  // a --set key path: camera.fov, object.mandelbulb.power, lights[0].color
  Interpolation interpolation = Interpolation::Linear;
  Ease ease = Ease::None;
  ValueKind kind = ValueKind::Number;
  std::vector<Keyframe> keys;  // sorted by frame, at least one
  int line = 0, column = 0;
};

// Camera moves: each sets camera.position and where the camera looks, every frame.
struct Orbit {
  // Unset values come from the scene's camera: the point it looks at, its distance, elevation
  // and azimuth.
  std::optional<Vec3d> target;
  std::optional<double> radius, elevation, start;  // degrees for the angles
  double turns = 1.0;  // around the z axis over the animation (frame n at n / frames turns)
};

// Toward a target along a straight line; each frame covers `speed` times the distance estimate
// at the camera, so the apparent speed stays constant however small the detail gets, and the
// camera never reaches the surface.
struct Dolly {
  std::optional<Vec3d> from, target;  // unset: the scene camera's position and target
  double speed = 0.02;
};

// Through waypoints on a centripetal Catmull-Rom spline at constant speed, pushed out of the
// surface wherever the distance estimate is below min_distance.
struct Path {
  std::vector<Vec3d> waypoints;
  std::optional<Vec3d> lookAt;  // unset: look ahead along the path
  double minDistance = 0.0;
};

struct CameraMove {
  enum class Type { None, Orbit, Dolly, Path };
  Type type = Type::None;
  Orbit orbit;
  Dolly dolly;
  Path path;
  int line = 0, column = 0;
};

struct Animation {
  int frames = 1;     // frames 0 .. frames - 1
  double fps = 24.0;  // frame n is at time n / fps
  // Camera motion blur: the shutter stays open this fraction of a frame's interval after the
  // frame's time (0: no blur).
  double shutter = 0.0;
  std::vector<Track> tracks;
  CameraMove camera;
  int line = 0, column = 0;
};

}  // namespace rm::anim
