#include "animator/animator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "anim/interpolate.h"
#include "sdf/evaluate.h"

namespace rm::anim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string list(const double* v, size_t n) {
  std::string s = "[";
  for (size_t i = 0; i < n; ++i) s += (i ? ", " : "") + number(v[i]);
  return s + "]";
}
std::string vec(const Vec3d& v) { return list(v.data(), 3); }

Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d mul(const Vec3d& a, double k) { return {a[0] * k, a[1] * k, a[2] * k}; }
double dot3(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double len(const Vec3d& a) { return std::sqrt(dot3(a, a)); }
Vec3d unit(const Vec3d& a) { return mul(a, 1.0 / len(a)); }

constexpr int kPathSamplesPerSegment = 64;

}  // namespace

Animator::Animator(const Scene& base, SceneReader read) : read_(std::move(read)) {
  if (!base.animation) throw std::invalid_argument("the scene has no animation section");
  animation_ = *base.animation;
  camera_ = base.camera;
  file_ = base.file;
  cameraTarget_ = {camera_.target.x, camera_.target.y, camera_.target.z};
  // Which tracks set integers: read the scene once with each number track's first key.
  for (size_t i = 0; i < animation_.tracks.size(); ++i) {
    const Track& tr = animation_.tracks[i];
    bool integer = false;
    if (tr.kind == ValueKind::Number || tr.kind == ValueKind::Vector) {
      const std::vector<double>& v = tr.keys.front().value;
      const std::string o = origin(i, static_cast<int>(tr.keys.front().frame));
      const Scene s = read_(
          {{tr.key, tr.kind == ValueKind::Number ? number(v[0]) : list(v.data(), v.size()), o}});
      integer =
          std::find(s.integerOrigins.begin(), s.integerOrigins.end(), o) != s.integerOrigins.end();
    }
    integer_.push_back(integer);
  }
  const CameraMove& move = animation_.camera;
  auto moveError = [&](const std::string& what) {
    return SceneError(file_, move.line, move.column, what);
  };
  if (move.type == CameraMove::Type::Orbit) {
    const Vec3d rel = sub({camera_.position.x, camera_.position.y, camera_.position.z},
                          move.orbit.target.value_or(cameraTarget_));
    if ((!move.orbit.elevation || !move.orbit.start || !move.orbit.radius) && !(len(rel) > 0.0))
      throw moveError(
          "animation.camera.orbit: the camera stands on the orbit's target, so its "
          "radius, elevation and start cannot come from the camera; give them");
  }
  if (move.type == CameraMove::Type::Path && !move.path.lookAt) {
    double extent = 0;
    for (const Vec3d& w : move.path.waypoints)
      extent = std::max(extent, len(sub(w, move.path.waypoints[0])));
    if (!(extent > 0.0))
      throw moveError(
          "animation.camera.path: the waypoints are all one point, so there is no way "
          "ahead to look along; give look_at");
  }
  if (animation_.camera.type == CameraMove::Type::Path) {
    const std::vector<Vec3d>& w = animation_.camera.path.waypoints;
    pathSamples_.push_back(w.front());
    pathLength_.push_back(0.0);
    for (size_t i = 0; i + 1 < w.size(); ++i) {
      const Vec3d p0 = i > 0 ? w[i - 1] : sub(mul(w[0], 2.0), w[1]);
      const Vec3d p3 = i + 2 < w.size() ? w[i + 2] : sub(mul(w[i + 1], 2.0), w[i]);
      for (int k = 1; k <= kPathSamplesPerSegment; ++k) {
        const std::vector<double> p = catmullRom(
            {p0.begin(), p0.end()}, {w[i].begin(), w[i].end()}, {w[i + 1].begin(), w[i + 1].end()},
            {p3.begin(), p3.end()}, static_cast<double>(k) / kPathSamplesPerSegment, 0.5);
        const Vec3d q{p[0], p[1], p[2]};
        pathLength_.push_back(pathLength_.back() + len(sub(q, pathSamples_.back())));
        pathSamples_.push_back(q);
      }
    }
  }
}

std::string Animator::origin(size_t track, double frame) const {
  const Track& t = animation_.tracks[track];
  return "animation track '" + t.key + "' (" + file_ + ":" + std::to_string(t.line) + ":" +
         std::to_string(t.column) + ") at frame " + number(frame);
}

std::vector<SceneEdit> Animator::trackEdits(double frame, std::vector<SceneEdit> out) {
  for (size_t i = 0; i < animation_.tracks.size(); ++i) {
    const Track& t = animation_.tracks[i];
    const std::vector<double> v = evaluateTrack(t, frame);
    std::string text;
    switch (t.kind) {
      case ValueKind::Number:
        text = integer_[i] ? std::to_string(std::lround(v[0])) : number(v[0]);
        break;
      case ValueKind::Vector:
        if (integer_[i]) {
          std::vector<double> r(v.size());
          for (size_t c = 0; c < v.size(); ++c) r[c] = static_cast<double>(std::lround(v[c]));
          text = list(r.data(), r.size());
        } else {
          text = list(v.data(), v.size());
        }
        break;
      case ValueKind::Direction:
        text = list(v.data(), v.size());
        break;
      case ValueKind::Rotation: {
        Vec3d axis;
        double degrees = 0;
        toAxisAngle({v[0], v[1], v[2], v[3]}, axis, degrees);
        text = "{axis: " + vec(axis) + ", angle: " + number(degrees) + "}";
        break;
      }
    }
    out.push_back({t.key, text, origin(i, frame)});
  }
  return out;
}

double Animator::distanceAt(int frame, const Vec3d& p) {
  if (frame != deFrame_) {
    deScene_ = compileScene(read_(trackEdits(static_cast<double>(frame), {})));
    deFrame_ = frame;
  }
  return rm::distanceAt<float>(
      deScene_->program,
      Vec3f(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])));
}

Vec3d Animator::dollyPosition(int frame) {
  const Dolly& d = animation_.camera.dolly;
  const Vec3d target = d.target.value_or(cameraTarget_);
  const Vec3d from =
      d.from.value_or(Vec3d{camera_.position.x, camera_.position.y, camera_.position.z});
  if (len(sub(target, from)) <= 0.0)
    throw SceneError(file_, animation_.camera.line, animation_.camera.column,
                     "animation.camera.dolly: the target is where the camera starts");
  const Vec3d dir = unit(sub(target, from));
  if (dolly_.empty()) {
    const double de = distanceAt(0, from);
    if (!(de > 0.0))
      throw SceneError(file_, animation_.camera.line, animation_.camera.column,
                       "animation.camera.dolly: the camera starts inside the surface (distance "
                       "estimate " +
                           number(de) + " at " + vec(from) + ")");
    dolly_.push_back(from);
  }
  while (static_cast<int>(dolly_.size()) <= frame) {
    const int k = static_cast<int>(dolly_.size()) - 1;
    const Vec3d p = dolly_.back();
    // A step of speed x the distance estimate stays inside the ball that the estimate leaves free
    // of surface; it never passes the target (half the remaining way at most) and stops a
    // thousandth of the way short of it (a target in empty space is approached, not reached).
    const double de = std::max(0.0, distanceAt(k, p));
    const double remaining = dot3(sub(target, p), dir) - 1e-3 * len(sub(target, from));
    const double step = std::min(d.speed * de, 0.5 * std::max(0.0, remaining));
    dolly_.push_back(add(p, mul(dir, step)));
  }
  return dolly_[frame];
}

Vec3d Animator::pathPoint(double s, Vec3d* tangent) const {
  const double total = pathLength_.back();
  s = std::clamp(s, 0.0, total);
  size_t i = std::upper_bound(pathLength_.begin(), pathLength_.end(), s) - pathLength_.begin();
  i = std::clamp<size_t>(i, 1, pathLength_.size() - 1);
  const double seg = pathLength_[i] - pathLength_[i - 1];
  const double t = seg > 0 ? (s - pathLength_[i - 1]) / seg : 0.0;
  const Vec3d p = add(pathSamples_[i - 1], mul(sub(pathSamples_[i], pathSamples_[i - 1]), t));
  if (tangent) {
    // Along the path over a few samples each way, smoother than one sample's chord.
    const size_t a = i >= 3 ? i - 3 : 0, b = std::min(pathSamples_.size() - 1, i + 2);
    *tangent = unit(sub(pathSamples_[b], pathSamples_[a]));
  }
  return p;
}

Vec3d Animator::cameraPosition(double frame) {
  const CameraMove& c = animation_.camera;
  const int n = animation_.frames;
  switch (c.type) {
    case CameraMove::Type::None:
      return {camera_.position.x, camera_.position.y, camera_.position.z};
    case CameraMove::Type::Orbit: {
      const Vec3d target = c.orbit.target.value_or(cameraTarget_);
      const Vec3d p0{camera_.position.x, camera_.position.y, camera_.position.z};
      const Vec3d rel = sub(p0, target);
      const double r = c.orbit.radius.value_or(len(rel));
      const double el = c.orbit.elevation ? *c.orbit.elevation * kPi / 180.0
                                          : std::asin(std::clamp(rel[2] / len(rel), -1.0, 1.0));
      const double start =
          c.orbit.start ? *c.orbit.start * kPi / 180.0 : std::atan2(rel[1], rel[0]);
      const double az = start + 2.0 * kPi * c.orbit.turns * frame / n;
      return add(target, {r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                          r * std::sin(el)});
    }
    case CameraMove::Type::Dolly: {
      // Between frames (a shutter's closing): along the step from one frame to the next.
      const int f0 = static_cast<int>(std::floor(frame));
      const Vec3d a = dollyPosition(f0);
      if (frame == f0) return a;
      return add(a, mul(sub(dollyPosition(f0 + 1), a), frame - f0));
    }
    case CameraMove::Type::Path: {
      const double s = n > 1 ? pathLength_.back() * frame / (n - 1) : 0.0;
      Vec3d p = pathPoint(s, nullptr);
      const double minD = c.path.minDistance;
      if (minD > 0.0) {
        // Out along the field's gradient until the estimate reaches min_distance.
        for (int it = 0; it < 32; ++it) {
          const int df = static_cast<int>(std::lround(frame));
          const double d = distanceAt(df, p);
          if (d >= minD) break;
          const double h = std::max(1e-4, 1e-3 * std::fabs(d));
          Vec3d g{};
          for (int a = 0; a < 3; ++a) {
            Vec3d lo = p, hi = p;
            lo[a] -= h;
            hi[a] += h;
            g[a] = distanceAt(df, hi) - distanceAt(df, lo);
          }
          if (!(len(g) > 0.0)) break;
          p = add(p, mul(unit(g), (minD - d) * 1.05));
        }
      }
      return p;
    }
  }
  return {};
}

void Animator::cameraEdits(double frame, std::vector<SceneEdit>& out) {
  const CameraMove& c = animation_.camera;
  if (c.type == CameraMove::Type::None) return;
  const std::string name = c.type == CameraMove::Type::Orbit   ? "orbit"
                           : c.type == CameraMove::Type::Dolly ? "dolly"
                                                               : "path";
  const std::string origin = "animation camera " + name + " (" + file_ + ":" +
                             std::to_string(c.line) + ":" + std::to_string(c.column) +
                             ") at frame " + number(frame);
  const Vec3d p = cameraPosition(frame);
  Vec3d target;
  switch (c.type) {
    case CameraMove::Type::Orbit:
      target = c.orbit.target.value_or(cameraTarget_);
      break;
    case CameraMove::Type::Dolly:
      target = c.dolly.target.value_or(cameraTarget_);
      break;
    default: {
      if (c.path.lookAt) {
        target = *c.path.lookAt;
      } else {
        const int n = animation_.frames;
        Vec3d tangent;
        pathPoint(n > 1 ? pathLength_.back() * frame / (n - 1) : 0.0, &tangent);
        target = add(p, mul(tangent, camera_.focusDistance));
      }
    }
  }
  out.push_back({"camera.position", vec(p), origin});
  if (camera_.fromDirection) {
    out.push_back({"camera.direction", vec(sub(target, p)), origin});
  } else {
    out.push_back({"camera.target", vec(target), origin});
  }
}

std::vector<SceneEdit> Animator::editsAtTime(double frame) {
  if (frame < 0 || frame > animation_.frames)
    throw std::invalid_argument("frame " + number(frame) + " is outside the animation");
  std::vector<SceneEdit> out;
  cameraEdits(frame, out);
  return trackEdits(frame, std::move(out));
}

std::unique_ptr<CompiledScene> Animator::compiledAt(int frame) {
  std::unique_ptr<CompiledScene> open = compileScene(sceneAt(frame));
  if (animation_.shutter > 0.0) {
    // Only the camera moves during the shutter; the rest of the scene is the frame's.
    const std::unique_ptr<CompiledScene> close =
        compileScene(read_(editsAtTime(frame + animation_.shutter)));
    // The axes are interpolated linearly: within a quarter turn they stay well defined.
    if (dot(open->camera.forward, close->camera.forward) <= 0.0f ||
        dot(open->camera.up, close->camera.up) <= 0.0f)
      throw SceneError(file_, animation_.line, animation_.column,
                       "animation.shutter: at frame " + std::to_string(frame) +
                           " the camera turns more than 90 degrees while the shutter is open; "
                           "use a smaller shutter or a slower move");
    // The kernel moves the camera's position and axes; a zoom or focus change is not blurred.
    const Camera& a = open->camera;
    const Camera& b = close->camera;
    auto same = [](const Vec3f& u, const Vec3f& v) {
      return u.x == v.x && u.y == v.y && u.z == v.z;
    };
    if (!same(a.position, b.position) || !same(a.forward, b.forward) || !same(a.right, b.right) ||
        !same(a.up, b.up)) {
      open->motionBlur = 1;
      open->shutterClose = close->camera;
    }
  }
  return open;
}

void Animator::check(const std::vector<int>& frames) {
  int width = 0, height = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::unique_ptr<CompiledScene> s = compiledAt(frames[i]);
    if (i == 0) {
      width = s->settings.width;
      height = s->settings.height;
    } else if (s->settings.width != width || s->settings.height != height) {
      throw SceneError(file_, animation_.line, animation_.column,
                       "animation: frame " + std::to_string(frames[i]) + " is " +
                           std::to_string(s->settings.width) + " x " +
                           std::to_string(s->settings.height) + " pixels, frame " +
                           std::to_string(frames[0]) + " " + std::to_string(width) + " x " +
                           std::to_string(height) + "; the frames of a sequence have one size");
    }
  }
}

}  // namespace rm::anim
