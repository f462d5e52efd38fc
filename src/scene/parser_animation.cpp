// The animation section (docs/scene-format.md, "animation"): frames or duration, tracks of
// keyed values and camera moves, read into anim::Animation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "anim/interpolate.h"
#include "scene/parser_internal.h"

namespace rm::parsing {

// The animation section (docs/scene-format.md, "animation").
anim::Animation SceneParser::animation(const YAML::Node& n) {
  anim::Animation a;
  a.line = n.Mark().line + 1;
  a.column = n.Mark().column + 1;
  MapReader m(r_, n, "animation");
  if (auto v = m.get("fps")) a.fps = r_.number(*v, "animation.fps", 0.0f, 1000.0f, true);
  if (auto v = m.get("shutter")) a.shutter = r_.number(*v, "animation.shutter", 0.0f, 1.0f);
  auto frames = m.get("frames");
  auto duration = m.get("duration");
  if (frames && duration)
    r_.failEither(*frames, *duration,
                  "animation: give either 'frames' or 'duration' (seconds), not both");
  if (frames) a.frames = r_.integer(*frames, "animation.frames", 1, 1000000);
  if (duration) {
    const double d = r_.number(*duration, "animation.duration", 0.0f, 1e6f, true);
    const double n = std::round(d * a.fps);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", a.fps);
    if (n < 1)
      r_.fail(*duration, "animation.duration: " + duration->Scalar() +
                             " seconds is less than one frame at " + rate + " frames a second");
    if (n > 1000000)
      r_.fail(*duration, "animation.duration: " + duration->Scalar() + " seconds at " + rate +
                             " frames a second is more than 1000000 frames");
    a.frames = static_cast<int>(n);
  }
  if (!frames && !duration)
    r_.fail(n, "animation: expected 'frames' (a count) or 'duration' (seconds)");
  std::set<std::string> animated;
  if (auto v = m.get("camera")) {
    a.camera = cameraMove(*v, a);
    for (const char* k : {"camera.position", "camera.target", "camera.direction"})
      animated.insert(k);
  }
  if (auto v = m.get("tracks")) {
    r_.plain(*v, "animation.tracks");
    if (!v->IsSequence())
      r_.fail(*v, "animation.tracks: expected a list of tracks, got " + Reader::show(*v));
    for (size_t i = 0; i < v->size(); ++i) {
      const std::string what = "animation.tracks[" + std::to_string(i) + "]";
      anim::Track t = track((*v)[i], what, a.fps);
      if (animated.count(t.key))
        r_.fail((*v)[i],
                what + ": " + t.key +
                    (a.camera.type != anim::CameraMove::Type::None && t.key.rfind("camera.", 0) == 0
                         ? " is set by the animation's camera move"
                         : " is animated by an earlier track"));
      animated.insert(t.key);
      a.tracks.push_back(std::move(t));
    }
  }
  if (a.tracks.empty() && a.camera.type == anim::CameraMove::Type::None)
    r_.fail(n, "animation: expected 'tracks' or a 'camera' move (nothing would change)");
  m.finish();
  return a;
}

anim::Track SceneParser::track(const YAML::Node& n, const std::string& what, double fps) {
  anim::Track t;
  t.line = n.Mark().line + 1;
  t.column = n.Mark().column + 1;
  MapReader m(r_, n, what);
  auto key = m.get("key");
  if (!key) r_.fail(n, what + ": expected a 'key', the scene value to animate (as --set names it)");
  r_.plain(*key, what + ".key");
  if (!key->IsScalar() || key->Scalar().empty())
    r_.fail(*key, what + ".key: expected a key path such as camera.fov, got " + Reader::show(*key));
  t.key = key->Scalar();
  trackInterpolation(m, what, t);
  if (auto v = m.get("ease")) {
    const std::string w = r_.word(*v, what + ".ease", {"none", "in", "out", "in-out"});
    t.ease = w == "none"  ? anim::Ease::None
             : w == "in"  ? anim::Ease::In
             : w == "out" ? anim::Ease::Out
                          : anim::Ease::InOut;
  }
  auto keys = m.get("keys");
  if (!keys)
    r_.fail(n, what + ": expected 'keys', a map from frames (or times such as 2.5s) to values");
  r_.plain(*keys, what + ".keys");
  if (!keys->IsMap() || keys->size() == 0)
    r_.fail(*keys, what +
                       ".keys: expected a map from frames (12) or times (2.5s) to values, "
                       "e.g. {0: 40, 48: 30}, got " +
                       Reader::show(*keys));
  for (auto it = keys->begin(); it != keys->end(); ++it) {
    anim::Keyframe k;
    k.line = it->first.Mark().line + 1;
    k.column = it->first.Mark().column + 1;
    const std::string at = r_.key(it->first, what + ".keys");
    const std::string kw = what + ".keys[" + at + "]";
    k.frame = keyTime(it->first, at, kw, fps);
    for (const anim::Keyframe& other : t.keys)
      if (other.frame == k.frame)
        r_.fail(it->first, kw + ": a second key at frame " + Reader::show(it->first));
    k.value = keyValue(it->second, kw, t);
    if (!t.keys.empty() && k.value.size() != t.keys.front().value.size())
      r_.fail(it->second, kw + ": expected " +
                              (t.keys.front().value.size() == 1
                                   ? std::string("a number, as the first key")
                                   : "a list of " + std::to_string(t.keys.front().value.size()) +
                                         " numbers, as the first key"));
    t.keys.push_back(std::move(k));
  }
  std::sort(t.keys.begin(), t.keys.end(),
            [](const anim::Keyframe& a, const anim::Keyframe& b) { return a.frame < b.frame; });
  if (t.kind == anim::ValueKind::Number && t.keys.front().value.size() > 1)
    t.kind = anim::ValueKind::Vector;
  m.finish();
  return t;
}

// A track's interpolation (a rotation slerps unless told otherwise) and the kind of value it
// animates, from its key.
void SceneParser::trackInterpolation(MapReader& m, const std::string& what, anim::Track& t) {
  const std::string last = t.key.substr(t.key.find_last_of(".]") + 1);
  const bool rotation = last == "rotate";
  std::optional<YAML::Node> interp = m.get("interpolation");
  if (interp) {
    const std::string w =
        r_.word(*interp, what + ".interpolation",
                {"step", "linear", "catmull-rom", "centripetal", "slerp", "squad"});
    t.interpolation = w == "step"          ? anim::Interpolation::Step
                      : w == "linear"      ? anim::Interpolation::Linear
                      : w == "catmull-rom" ? anim::Interpolation::CatmullRom
                      : w == "centripetal" ? anim::Interpolation::Centripetal
                      : w == "slerp"       ? anim::Interpolation::Slerp
                                           : anim::Interpolation::Squad;
  } else if (rotation) {
    t.interpolation = anim::Interpolation::Slerp;
  }
  const bool spherical = t.interpolation == anim::Interpolation::Slerp ||
                         t.interpolation == anim::Interpolation::Squad;
  if (rotation && !spherical && t.interpolation != anim::Interpolation::Step)
    r_.fail(*interp,
            what + ".interpolation: a rotation (" + t.key + ") turns with step, slerp or squad");
  if (!rotation && t.interpolation == anim::Interpolation::Squad)
    r_.fail(*interp, what +
                         ".interpolation: squad is for rotations (a node's rotate); use "
                         "slerp for a direction or a spline for other values");
  t.kind = rotation                                        ? anim::ValueKind::Rotation
           : t.interpolation == anim::Interpolation::Slerp ? anim::ValueKind::Direction
                                                           : anim::ValueKind::Number;
}

// "12" (a frame) or "2.5s" (seconds).
double SceneParser::keyTime(const YAML::Node& k, const std::string& at, const std::string& what,
                            double fps) {
  const bool seconds = !at.empty() && at.back() == 's';
  YAML::Node num(seconds ? at.substr(0, at.size() - 1) : at);
  double v = 0;
  bool ok = true;
  try {
    v = r_.number(num, what, 0.0f, 1e7f);
  } catch (const SceneError&) {
    ok = false;
  }
  if (!ok)
    r_.fail(k, what +
                   ": expected a frame number (12) or a time in seconds (2.5s) at least 0, "
                   "got '" +
                   at + "'");
  // Times land on frames where they are meant to (0.1 s at 30 fps is frame 3, not 3.0000001).
  const double f = seconds ? v * fps : v;
  return std::fabs(f - std::round(f)) < 1e-4 ? std::round(f) : f;
}

std::vector<double> SceneParser::keyValue(const YAML::Node& v, const std::string& what,
                                          const anim::Track& t) {
  switch (t.kind) {
    case anim::ValueKind::Rotation: {
      anim::Quat q;
      r_.plain(v, what);
      if (v.IsMap()) {
        const AxisAngle aa = axisAngle(r_, v, what);
        q = anim::quatFromAxisAngle({aa.axis.x, aa.axis.y, aa.axis.z}, aa.degrees);
      } else if (v.IsSequence()) {
        const Vec3f e = r_.vec3(v, what);
        q = anim::quatFromEuler({e.x, e.y, e.z});
      } else {
        r_.fail(v, what + ": expected a rotation, [x, y, z] degrees or {axis, angle}, got " +
                       Reader::show(v));
      }
      return {q.w, q.x, q.y, q.z};
    }
    case anim::ValueKind::Direction: {
      const Vec3f d = r_.direction(v, what);
      return {d.x, d.y, d.z};
    }
    default:
      break;
  }
  r_.plain(v, what);
  if (v.IsSequence()) {
    if (v.size() == 0 || v.size() > 16)
      r_.fail(v, what + ": expected a number or a list of 1 to 16 numbers, got " + Reader::show(v));
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i)
      out.push_back(r_.number(v[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }
  if (!v.IsScalar())
    r_.fail(v, what + ": expected a number or a list of numbers, got " + Reader::show(v));
  return {r_.number(v, what)};
}

std::optional<anim::Vec3d> SceneParser::point(MapReader& m, const std::string& key,
                                              const std::string& what) {
  if (auto v = m.get(key)) {
    const Vec3f p = r_.vec3(*v, what + "." + key);
    return anim::Vec3d{p.x, p.y, p.z};
  }
  return std::nullopt;
}

anim::CameraMove SceneParser::cameraMove(const YAML::Node& n, const anim::Animation&) {
  anim::CameraMove c;
  c.line = n.Mark().line + 1;
  c.column = n.Mark().column + 1;
  r_.plain(n, "animation.camera");
  if (!n.IsMap() || n.size() != 1)
    r_.fail(n,
            "animation.camera: expected one camera move, {orbit: {...}}, {dolly: {...}} or "
            "{path: {...}}, got " +
                Reader::show(n));
  const std::string type = r_.key(n.begin()->first, "animation.camera");
  const YAML::Node body = n.begin()->second;
  const std::string what = "animation.camera." + type;
  if (type == "orbit") {
    c.type = anim::CameraMove::Type::Orbit;
    MapReader m(r_, body, what);
    c.orbit.target = point(m, "target", what);
    if (auto v = m.get("radius"))
      c.orbit.radius = r_.number(*v, what + ".radius", 0.0f, kNoMax, true);
    if (auto v = m.get("elevation"))
      c.orbit.elevation = r_.number(*v, what + ".elevation", -89.9f, 89.9f);
    if (auto v = m.get("start")) c.orbit.start = r_.number(*v, what + ".start");
    if (auto v = m.get("turns")) c.orbit.turns = r_.number(*v, what + ".turns", -1000.0f, 1000.0f);
    m.finish();
  } else if (type == "dolly") {
    c.type = anim::CameraMove::Type::Dolly;
    MapReader m(r_, body, what);
    c.dolly.from = point(m, "from", what);
    c.dolly.target = point(m, "target", what);
    if (auto v = m.get("speed")) c.dolly.speed = r_.number(*v, what + ".speed", 0.0f, 0.5f, true);
    m.finish();
  } else if (type == "path") {
    c.type = anim::CameraMove::Type::Path;
    MapReader m(r_, body, what);
    auto w = m.get("waypoints");
    if (!w) r_.fail(body, what + ": expected 'waypoints', a list of at least 2 points");
    r_.plain(*w, what + ".waypoints");
    if (!w->IsSequence() || w->size() < 2)
      r_.fail(*w,
              what + ".waypoints: expected a list of at least 2 points, got " + Reader::show(*w));
    for (size_t i = 0; i < w->size(); ++i) {
      const Vec3f p = r_.vec3((*w)[i], what + ".waypoints[" + std::to_string(i) + "]");
      c.path.waypoints.push_back({p.x, p.y, p.z});
    }
    c.path.lookAt = point(m, "look_at", what);
    if (auto v = m.get("min_distance"))
      c.path.minDistance = r_.number(*v, what + ".min_distance", 0.0f);
    m.finish();
  } else {
    r_.fail(n.begin()->first,
            "animation.camera: expected orbit, dolly or path, got '" + type + "'");
  }
  return c;
}

}  // namespace rm::parsing
