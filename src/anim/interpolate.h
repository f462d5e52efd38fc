// Evaluating tracks between their keys: easing, step, linear, uniform and centripetal
// Catmull-Rom splines, and rotations on quaternions (slerp, squad) so that orientations turn the
// short way without flips. Double precision throughout; values reach the scene as decimal text.
#pragma once

#include <vector>

#include "anim/animation.h"

namespace rm::anim {

// u in [0, 1] -> [0, 1]: In = u^2, Out = 1 - (1 - u)^2, InOut = smoothstep 3u^2 - 2u^3.
double ease(Ease e, double u);

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};
Quat quatFromAxisAngle(const Vec3d& axis, double degrees);  // axis of any non-zero length
// The scene format's [x, y, z]: about x, then y, then z (fixed axes): q = qz qy qx.
Quat quatFromEuler(const Vec3d& degrees);
// A unit axis and an angle in [0, 180] degrees (axis [0, 0, 1] for no rotation).
void toAxisAngle(const Quat& q, Vec3d& axis, double& degrees);
Quat operator*(const Quat& a, const Quat& b);
double dot(const Quat& a, const Quat& b);
// Along the shorter great circle (q and -q are the same rotation).
Quat slerp(const Quat& a, Quat b, double t);
// Shoemake's spherical quadrangle between q1 and q2 with neighbours q0 and q3 (C1 across keys).
Quat squad(const Quat& q0, const Quat& q1, const Quat& q2, const Quat& q3, double t);
// Unit a and b (any non-zero length) along their great circle; exactly opposite directions turn
// about an axis perpendicular to a, chosen the same way every time.
Vec3d slerpDirection(const Vec3d& a, const Vec3d& b, double t);

// Catmull-Rom between p1 and p2 (t from 0 to 1) with neighbours p0 and p3, in the Barry-Goldman
// form with knot spacing |p_{i+1} - p_i|^alpha: alpha 0 is the uniform spline (tangent at p1:
// (p2 - p0) / 2), 1/2 the centripetal one. Vectors of equal length.
std::vector<double> catmullRom(const std::vector<double>& p0, const std::vector<double>& p1,
                               const std::vector<double>& p2, const std::vector<double>& p3,
                               double t, double alpha);

// The track's value at a (fractional) frame: held before its first key and after its last.
// Rotations come back as a unit quaternion (w, x, y, z), directions as unit vectors.
std::vector<double> evaluateTrack(const Track& track, double frame);

}  // namespace rm::anim
