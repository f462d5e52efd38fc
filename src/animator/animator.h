// A scene's animation turned into scenes, frame by frame: the edits that set each track's value
// and the camera move's position and aim at a frame, as `--set` would (the same key paths, the
// values as decimal text), read by the scene's own parser. So frame k of an animation is exactly
// the still render of the scene with those values set, and every value is checked by the rules of
// the file.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rm::anim {

// Reads the scene with a frame's edits applied first (a driver's own changes, such as the
// command line's --set, after them).
using SceneReader = std::function<Scene(const std::vector<SceneEdit>& frameEdits)>;

class Animator {
 public:
  // base: the scene as read with no frame edits; its animation section drives the frames.
  // Throws std::invalid_argument when the scene has no animation.
  Animator(const Scene& base, SceneReader read);

  const Animation& animation() const { return animation_; }
  int frames() const { return animation_.frames; }
  double fps() const { return animation_.fps; }

  // The edits that make frame f's scene: the camera move's, then each track's, in order.
  std::vector<SceneEdit> editsAt(int frame) { return editsAtTime(frame); }
  Scene sceneAt(int frame) { return read_(editsAt(frame)); }
  // Frame f compiled; with a shutter (animation.shutter), the camera at the shutter's closing
  // (frame f + shutter) too, for the kernel's camera motion blur.
  std::unique_ptr<CompiledScene> compiledAt(int frame);

  // Reads the scene of each frame once, so that a value out of range at some frame (a spline
  // overshooting, say) is reported before anything renders, and that every frame has one size.
  // Throws SceneError naming the track and the frame.
  void check(const std::vector<int>& frames);

  // The camera position at a frame (for tests: a dolly never enters the surface).
  Vec3d cameraPosition(double frame);
  // The distance estimate of frame f's scene at a point (the scene with its tracks applied).
  double distanceAt(int frame, const Vec3d& p);

 private:
  // Fractional frames are times inside a frame's shutter interval.
  std::vector<SceneEdit> editsAtTime(double frame);
  std::string origin(size_t track, double frame) const;
  std::vector<SceneEdit> trackEdits(double frame, std::vector<SceneEdit> out);
  void cameraEdits(double frame, std::vector<SceneEdit>& out);
  Vec3d dollyPosition(int frame);
  Vec3d pathPoint(double s, Vec3d* tangent) const;

  Animation animation_;
  SceneReader read_;
  CameraSpec camera_;     // the scene's camera, for the moves' defaults
  Vec3d cameraTarget_{};  // where it looks: position + forward * focus distance
  std::string file_;
  std::vector<bool> integer_;       // per track: the key takes integers (rounded values)
  std::vector<Vec3d> dolly_;        // dolly positions of frames 0 .. size - 1
  std::vector<double> pathLength_;  // path: cumulative arc length at each table sample
  std::vector<Vec3d> pathSamples_;
  // One compiled scene per frame for distance estimates, kept for the latest frame.
  int deFrame_ = -1;
  std::unique_ptr<CompiledScene> deScene_;
};

}  // namespace rm::anim
