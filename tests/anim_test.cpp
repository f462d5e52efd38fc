// Animation: interpolation against hand-computed values, frame specs and output patterns, the
// animation section's errors, and the animator's frames (tracks as --set edits, camera moves that
// keep out of the surface).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "anim/frames.h"
#include "anim/interpolate.h"
#include "animator/animator.h"
#include "backends/backends.h"
#include "engine/job.h"
#include "scene/scene.h"
#include "sdf/evaluate.h"
#include "source_dir.h"

namespace {

using namespace rm;
using namespace rm::anim;

Track track(Interpolation interp, std::vector<std::pair<double, std::vector<double>>> keys,
            ValueKind kind = ValueKind::Number) {
  Track t;
  t.interpolation = interp;
  t.kind = kind;
  for (auto& [f, v] : keys) t.keys.push_back({f, v, 0, 0});
  return t;
}

double angleBetween(const Quat& a, const Quat& b) {  // degrees of the rotation a^-1 b
  const double c = std::min(1.0, std::fabs(dot(a, b)));
  return 2.0 * std::acos(c) * 180.0 / 3.14159265358979323846;
}

TEST(Interpolation, EaseKeepsEndsAndShapesTheMiddle) {
  for (Ease e : {Ease::None, Ease::In, Ease::Out, Ease::InOut}) {
    EXPECT_EQ(ease(e, 0.0), 0.0);
    EXPECT_EQ(ease(e, 1.0), 1.0);
  }
  EXPECT_DOUBLE_EQ(ease(Ease::None, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(ease(Ease::In, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(ease(Ease::Out, 0.5), 0.75);
  EXPECT_DOUBLE_EQ(ease(Ease::InOut, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(ease(Ease::InOut, 0.25), 0.15625);  // 3/16 - 2/64
}

TEST(Interpolation, LinearAndStepBetweenKeysAndHeldOutside) {
  const Track lin = track(Interpolation::Linear, {{0, {30}}, {10, {60}}, {20, {40}}});
  EXPECT_DOUBLE_EQ(evaluateTrack(lin, 5)[0], 45.0);
  EXPECT_DOUBLE_EQ(evaluateTrack(lin, 15)[0], 50.0);
  EXPECT_DOUBLE_EQ(evaluateTrack(lin, 10)[0], 60.0);
  EXPECT_DOUBLE_EQ(evaluateTrack(lin, -3)[0], 30.0);
  EXPECT_DOUBLE_EQ(evaluateTrack(lin, 99)[0], 40.0);
  Track eased = lin;
  eased.ease = Ease::In;  // track time u^2: frame 10 of 0..20 is u = 0.5 -> frame 5 -> 45
  EXPECT_DOUBLE_EQ(evaluateTrack(eased, 10)[0], 45.0);
  const Track step = track(Interpolation::Step, {{0, {1}}, {10, {2}}, {20, {3}}});
  EXPECT_EQ(evaluateTrack(step, 9.99)[0], 1.0);
  EXPECT_EQ(evaluateTrack(step, 10)[0], 2.0);
  EXPECT_EQ(evaluateTrack(step, 19)[0], 2.0);
  EXPECT_EQ(evaluateTrack(step, 20)[0], 3.0);
  const Track vec = track(Interpolation::Linear, {{0, {0, -4, 0}}, {10, {0, -4, 2}}});
  EXPECT_EQ(evaluateTrack(vec, 5), (std::vector<double>{0, -4, 1}));
}

TEST(Interpolation, CatmullRomPassesThroughKeysWithTheTangentsOfTheDefinition) {
  const std::vector<double> p0{0}, p1{1}, p2{3}, p3{4};
  EXPECT_DOUBLE_EQ(catmullRom(p0, p1, p2, p3, 0.0, 0.0)[0], 1.0);
  EXPECT_DOUBLE_EQ(catmullRom(p0, p1, p2, p3, 1.0, 0.0)[0], 3.0);
  // Tangents (p2 - p0) / 2 = 1.5 at p1 and (p3 - p1) / 2 = 1.5 at p2, by central differences.
  const double h = 1e-6;
  const double d1 =
      (catmullRom(p0, p1, p2, p3, h, 0.0)[0] - catmullRom(p0, p1, p2, p3, 0, 0.0)[0]) / h;
  const double d2 =
      (catmullRom(p0, p1, p2, p3, 1.0, 0.0)[0] - catmullRom(p0, p1, p2, p3, 1.0 - h, 0.0)[0]) / h;
  EXPECT_NEAR(d1, 1.5, 1e-5);
  EXPECT_NEAR(d2, 1.5, 1e-5);
  // The centripetal spline also passes through its keys (Barry-Goldman with sqrt spacing).
  const std::vector<double> a{0, 0}, b{1, 0}, c{1, 1}, d{5, 1};
  const std::vector<double> s0 = catmullRom(a, b, c, d, 0.0, 0.5),
                            s1 = catmullRom(a, b, c, d, 1.0, 0.5);
  EXPECT_NEAR(s0[0], 1.0, 1e-12);
  EXPECT_NEAR(s0[1], 0.0, 1e-12);
  EXPECT_NEAR(s1[0], 1.0, 1e-12);
  EXPECT_NEAR(s1[1], 1.0, 1e-12);
  // Collinear, evenly spaced points: both splines are the straight line at constant speed.
  EXPECT_NEAR(catmullRom({0}, {1}, {2}, {3}, 0.3, 0.5)[0], 1.3, 1e-12);
  EXPECT_NEAR(catmullRom({0}, {1}, {2}, {3}, 0.3, 0.0)[0], 1.3, 1e-12);
}

TEST(Interpolation, SplineTracksReflectTheirEndsAndHitEveryKey) {
  for (Interpolation i : {Interpolation::CatmullRom, Interpolation::Centripetal}) {
    const Track t = track(i, {{0, {6}}, {48, {10}}, {95, {6}}});
    EXPECT_NEAR(evaluateTrack(t, 0)[0], 6.0, 1e-12);
    EXPECT_NEAR(evaluateTrack(t, 48)[0], 10.0, 1e-12);
    EXPECT_NEAR(evaluateTrack(t, 95)[0], 6.0, 1e-12);
    const double mid = evaluateTrack(t, 24)[0];
    EXPECT_GT(mid, 6.0);
    EXPECT_LT(mid, 10.5);
  }
  // Uniform spline, end tangent with the reflected neighbour 2 p0 - p1: p1 - p0 a segment.
  const Track t = track(Interpolation::CatmullRom, {{0, {0}}, {10, {10}}, {20, {0}}});
  const double h = 1e-4;
  EXPECT_NEAR((evaluateTrack(t, h)[0] - evaluateTrack(t, 0)[0]) / h, 1.0,
              1e-3);  // 10 per 10 frames
}

TEST(Interpolation, SlerpOfRotations180DegreesApartTurnsHalfWayWithoutFlips) {
  const Quat a = quatFromAxisAngle({0, 0, 1}, 0), b = quatFromAxisAngle({0, 0, 1}, 180);
  const Quat m = slerp(a, b, 0.5);
  EXPECT_NEAR(dot(m, m), 1.0, 1e-12);
  EXPECT_NEAR(angleBetween(m, quatFromAxisAngle({0, 0, 1}, 90)), 0.0, 1e-6);
  // q and -q are one rotation: slerp takes the short way either way (10 -> 350 degrees is 20).
  const Quat c = quatFromAxisAngle({1, 0, 0}, 10), d = quatFromAxisAngle({1, 0, 0}, 350);
  const Quat half = slerp(c, d, 0.5);
  EXPECT_NEAR(angleBetween(half, quatFromAxisAngle({1, 0, 0}, 0)), 0.0, 1e-6);
  const Quat negD{-d.w, -d.x, -d.y, -d.z};
  EXPECT_NEAR(angleBetween(slerp(c, negD, 0.5), half), 0.0, 1e-6);
  // Constant angular speed: a quarter of the way is a quarter of the angle.
  EXPECT_NEAR(angleBetween(a, slerp(a, quatFromAxisAngle({0, 1, 0}, 120), 0.25)), 30.0, 1e-6);
}

TEST(Interpolation, EulerAnglesFollowTheSceneFormatsOrder) {
  // [90, 0, 90]: about x, then about z: x -> x -> y, y -> z -> z, so the product is Rz Rx.
  const Quat q = quatFromEuler({90, 0, 90});
  const Quat e = quatFromAxisAngle({0, 0, 1}, 90) * quatFromAxisAngle({1, 0, 0}, 90);
  EXPECT_NEAR(angleBetween(q, e), 0.0, 1e-9);
  Vec3d axis;
  double deg = 0;
  toAxisAngle(quatFromAxisAngle({0, 2, 0}, 72), axis, deg);
  EXPECT_NEAR(deg, 72.0, 1e-9);
  EXPECT_NEAR(axis[1], 1.0, 1e-12);
}

TEST(Interpolation, SquadMeetsItsKeysAndTurnsSmoothly) {
  const Quat q0 = quatFromAxisAngle({0, 0, 1}, 0), q1 = quatFromAxisAngle({0, 0, 1}, 40),
             q2 = quatFromAxisAngle({0, 1, 1}, 100), q3 = quatFromAxisAngle({1, 0, 0}, 30);
  EXPECT_NEAR(angleBetween(squad(q0, q1, q2, q3, 0.0), q1), 0.0, 1e-6);
  EXPECT_NEAR(angleBetween(squad(q0, q1, q2, q3, 1.0), q2), 0.0, 1e-6);
  // Continuous across the key q2: the segment before and the one after meet there.
  const Quat q4 = quatFromAxisAngle({1, 1, 0}, 10);
  EXPECT_NEAR(angleBetween(squad(q1, q2, q3, q4, 0.0), squad(q0, q1, q2, q3, 1.0)), 0.0, 1e-6);
  // Small steps make small turns (no flip anywhere).
  for (int i = 0; i < 100; ++i)
    EXPECT_LT(
        angleBetween(squad(q0, q1, q2, q3, i / 100.0), squad(q0, q1, q2, q3, (i + 1) / 100.0)),
        3.0);
}

TEST(Interpolation, DirectionsTurnOnTheirGreatCircleEvenWhenOpposite) {
  const Vec3d m = slerpDirection({1, 0, 0}, {0, 3, 0}, 0.5);
  EXPECT_NEAR(m[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(m[1], std::sqrt(0.5), 1e-12);
  const Vec3d o = slerpDirection({0, 0, 2}, {0, 0, -1}, 0.5);  // opposite: any perpendicular
  EXPECT_NEAR(o[0] * o[0] + o[1] * o[1] + o[2] * o[2], 1.0, 1e-12);
  EXPECT_NEAR(o[2], 0.0, 1e-12);
  EXPECT_EQ(o, slerpDirection({0, 0, 2}, {0, 0, -1}, 0.5));  // the same way every time
}

TEST(FrameSpecs, ParseRangesStepsListsAndAll) {
  EXPECT_EQ(parseFrameSpec("7", 10), (std::vector<int>{7}));
  EXPECT_EQ(parseFrameSpec("0-3", 10), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(parseFrameSpec("0-9:4", 10), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(parseFrameSpec("1,5,7-8", 10), (std::vector<int>{1, 5, 7, 8}));
  EXPECT_EQ(parseFrameSpec("all", 3), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(parseFrameSpec("9,0", 10), (std::vector<int>{9, 0}));
}

TEST(FrameSpecs, RejectBadRangesWithClearMessages) {
  auto message = [](const std::string& spec, int count) {
    try {
      parseFrameSpec(spec, count);
    } catch (const FrameSpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("5-3", 10), "--frames 5-3: the range '5-3' ends before it starts");
  EXPECT_EQ(message("0-100", 100),
            "--frames 0-100: frame 100 (in '0-100') is past the animation's last frame, 99");
  EXPECT_EQ(message("1,1", 10), "--frames 1,1: frame 1 is listed twice");
  EXPECT_EQ(message("0-9:0", 10), "--frames 0-9:0: the step in '0-9:0' must be at least 1");
  EXPECT_EQ(message("4:2", 10), "--frames 4:2: '4:2': a step needs a range, A-B:STEP");
  for (const char* bad : {"a", "-3", "1,,2", "1-", "+4", "1.5", "0-x"})
    EXPECT_NE(message(bad, 10).find("is not a frame, a range A-B or A-B:STEP"), std::string::npos)
        << bad << ": " << message(bad, 10);
  EXPECT_NE(message("", 10).find("expected frames"), std::string::npos);
}

TEST(FrameChunks, ChunkIOfKIsFramesIKToIKPlusKClippedToTheAnimation) {
  EXPECT_TRUE(isChunkSpec("chunk:8"));
  EXPECT_TRUE(isChunkSpec("chunk:"));
  EXPECT_FALSE(isChunkSpec("all"));
  EXPECT_FALSE(isChunkSpec("0-9,chunk:2"));
  EXPECT_EQ(parseChunkSize("chunk:8"), 8);
  EXPECT_EQ(parseChunkSize("chunk:1"), 1);
  EXPECT_EQ(chunkFrames(0, 4, 10), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(chunkFrames(1, 4, 10), (std::vector<int>{4, 5, 6, 7}));
  EXPECT_EQ(chunkFrames(2, 4, 10), (std::vector<int>{8, 9}));    // the last chunk is short
  EXPECT_TRUE(chunkFrames(3, 4, 10).empty());                    // past the end: nothing
  EXPECT_TRUE(chunkFrames(1000000000, 1000000000, 96).empty());  // no overflow
  EXPECT_EQ(chunkFrames(0, 1000, 3), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(chunkCount(4, 10), 3);
  EXPECT_EQ(chunkCount(5, 10), 2);
  EXPECT_EQ(chunkCount(8, 96), 12);
  EXPECT_EQ(chunkCount(1000, 3), 1);
  EXPECT_EQ(chunkCount(2147483647, 2147483647), 1);
  // Every frame is in exactly one chunk, in order.
  std::vector<int> all;
  for (int i = 0; i < chunkCount(7, 50); ++i)
    for (int f : chunkFrames(i, 7, 50)) all.push_back(f);
  EXPECT_EQ(all, parseFrameSpec("all", 50));
}

TEST(FrameChunks, IndicesComeFromTheOptionOrTheSlurmArrayTaskAndBadOnesAreNamed) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const FrameSpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(parseChunkIndex("0"), 0);
  EXPECT_EQ(parseChunkIndex("17"), 17);
  for (const char* bad : {"", "-1", "+1", "1.5", "abc", " 3", "3 ", "99999999999"})
    EXPECT_FALSE(parseChunkIndex(bad).has_value()) << bad;
  EXPECT_EQ(chunkIndexFromOption("3"), 3);
  EXPECT_EQ(chunkIndexFromSlurm("chunk:8", "5"), 5);
  for (const char* bad : {"chunk:abc", "chunk:", "chunk:0", "chunk:-2", "chunk:1.5", "chunk:+3"})
    EXPECT_EQ(message([&] { parseChunkSize(bad); }),
              std::string("--frames ") + bad +
                  ": expected chunk:K, K the number of frames of a chunk (a whole number from 1), "
                  "e.g. chunk:10");
  EXPECT_EQ(message([] { chunkIndexFromOption("x"); }),
            "--chunk x: expected a chunk number, a whole number from 0 (chunk 0 is the first "
            "frames)");
  EXPECT_EQ(message([] { chunkIndexFromSlurm("chunk:8", nullptr); }),
            "--frames chunk:8: SLURM_ARRAY_TASK_ID is not set; it names the chunk in a task of a "
            "Slurm job array (sbatch --array=0-N); elsewhere give the chunk with --chunk I");
  EXPECT_EQ(message([] { chunkIndexFromSlurm("chunk:8", "abc"); }),
            "--frames chunk:8: SLURM_ARRAY_TASK_ID is 'abc', not a chunk number (a whole number "
            "from 0)");
  EXPECT_EQ(message([] { chunkIndexFromSlurm("chunk:8", ""); }),
            "--frames chunk:8: SLURM_ARRAY_TASK_ID is '', not a chunk number (a whole number "
            "from 0)");
}

TEST(FramePatterns, FormatFrameNumbersAndRejectOtherConversions) {
  EXPECT_EQ(framePath("frames/bulb_%04d.png", 7), "frames/bulb_0007.png");
  EXPECT_EQ(framePath("f%d.png", 123), "f123.png");
  EXPECT_EQ(framePath("f%3d.png", 5), "f  5.png");
  EXPECT_EQ(framePath("100%%_%02d.exr", 3), "100%_03.exr");
  EXPECT_TRUE(hasFramePattern("a_%04d.png"));
  EXPECT_FALSE(hasFramePattern("100%%.png"));
  EXPECT_NO_THROW(checkFramePattern("a_%04d.png"));
  EXPECT_THROW(checkFramePattern("a.png"), FrameSpecError);
  EXPECT_THROW(checkFramePattern("a_%s.png"), FrameSpecError);
  EXPECT_THROW(checkFramePattern("a_%d_%d.png"), FrameSpecError);
}

std::string animated(const std::string& animation) {
  return "camera: {position: [0, -4, 0], target: [0, 0, 0]}\n"
         "object: {sphere: {radius: 1}, rotate: [0, 0, 0]}\n"
         "animation:\n" +
         animation;
}

std::string parseError(const std::string& text) {
  try {
    parseScene(text, "a.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AnimationSection, IsReadWithKeysAtFramesAndTimes) {
  const Scene s =
      parseScene(animated("  duration: 2\n  fps: 12\n  tracks:\n"
                          "    - {key: camera.fov, interpolation: centripetal, ease: in-out, "
                          "keys: {1s: 40, 0: 30, 18: 35}}\n"),
                 "a.yaml");
  ASSERT_TRUE(s.animation);
  EXPECT_EQ(s.animation->frames, 24);
  ASSERT_EQ(s.animation->tracks.size(), 1u);
  const Track& t = s.animation->tracks[0];
  EXPECT_EQ(t.interpolation, Interpolation::Centripetal);
  EXPECT_EQ(t.ease, Ease::InOut);
  ASSERT_EQ(t.keys.size(), 3u);  // sorted by frame: 0, 12 (1 s), 18
  EXPECT_EQ(t.keys[1].frame, 12.0);
  EXPECT_EQ(t.keys[1].value[0], 40.0);
  EXPECT_EQ(t.line, 7);
}

TEST(AnimationSection, KeyTimesLandOnTheirFrames) {
  // 0.1 s at 30 fps is frame 3 exactly (not 3.0000001, which a step track would reach a frame
  // late), and so a duplicate of a key at frame 3.
  const Scene s = parseScene(animated("  frames: 10\n  fps: 30\n  tracks:\n    - {key: camera.fov, "
                                      "interpolation: step, keys: {0s: 30, 0.1s: 40}}\n"),
                             "a.yaml");
  EXPECT_EQ(s.animation->tracks[0].keys[1].frame, 3.0);
  EXPECT_EQ(evaluateTrack(s.animation->tracks[0], 3)[0], 40.0);
  EXPECT_NE(parseError(animated("  frames: 10\n  fps: 30\n  tracks:\n    - {key: camera.fov, "
                                "keys: {3: 30, 0.1s: 40}}\n"))
                .find("a second key at frame"),
            std::string::npos);
  EXPECT_NE(
      parseError(animated("  duration: 100000\n  fps: 1000\n  tracks:\n    - {key: camera.fov, "
                          "keys: {0: 30}}\n"))
          .find("is more than 1000000 frames"),
      std::string::npos);
}

TEST(AnimationSection, ErrorsNameTheLineColumnAndWhatWasExpected) {
  EXPECT_EQ(parseError(animated("  frames: 10\n  tracks:\n    - {key: camera.fov, keys: {0: 1}, "
                                "spline: 3}\n")),
            "a.yaml:6:39: error: unknown key 'spline' in animation.tracks[0]; expected one of: "
            "key, interpolation, ease, keys");
  EXPECT_EQ(
      parseError(animated("  frames: 10\n  duration: 2\n  tracks: []\n")),
      "a.yaml:5:13: error: animation: give either 'frames' or 'duration' (seconds), not both");
  EXPECT_EQ(parseError(animated("  fps: 24\n  tracks: []\n")),
            "a.yaml:4:3: error: animation: expected 'frames' (a count) or 'duration' (seconds)");
  EXPECT_NE(
      parseError(animated("  frames: 10\n  tracks:\n    - {key: camera.fov, keys: {0: 1, x: 2}}\n"))
          .find("a.yaml:6:38: error: animation.tracks[0].keys[x]: expected a frame number (12) "
                "or a time in seconds (2.5s)"),
      std::string::npos);
  EXPECT_NE(parseError(animated("  frames: 10\n  tracks:\n    - {key: camera.fov, keys: {0: 1}}\n"
                                "    - {key: camera.fov, keys: {0: 2}}\n"))
                .find("camera.fov is animated by an earlier track"),
            std::string::npos);
  EXPECT_NE(parseError(animated("  frames: 10\n  tracks:\n    - {key: camera.fov, interpolation: "
                                "squad, keys: {0: 1}}\n"))
                .find("squad is for rotations"),
            std::string::npos);
  EXPECT_NE(
      parseError(animated("  frames: 10\n  tracks:\n    - {key: object.rotate, interpolation: "
                          "linear, keys: {0: [0, 0, 0]}}\n"))
          .find("a rotation (object.rotate) turns with step, slerp or squad"),
      std::string::npos);
  EXPECT_NE(parseError(animated("  frames: 10\n  tracks:\n    - {key: camera.position, keys: {0: "
                                "[0, 1, 2], 5: 3}}\n"))
                .find("expected a list of 3 numbers, as the first key"),
            std::string::npos);
  EXPECT_NE(parseError(animated("  frames: 10\n  camera: {orbit: {}}\n  tracks:\n"
                                "    - {key: camera.position, keys: {0: [0, 1, 2]}}\n"))
                .find("camera.position is set by the animation's camera move"),
            std::string::npos);
  EXPECT_NE(parseError(animated("  frames: 10\n  camera: {spin: {}}\n"))
                .find("expected orbit, dolly or path"),
            std::string::npos);
  EXPECT_NE(parseError(animated("  frames: 10\n")).find("nothing would change"), std::string::npos);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Animator animatorOf(const std::string& text, const std::string& file = "t.yaml") {
  const Scene base = parseScene(text, file);
  return Animator(
      base, [text, file](const std::vector<SceneEdit>& e) { return parseScene(text, file, e); });
}

std::string editValue(const std::vector<SceneEdit>& edits, const std::string& key) {
  for (const SceneEdit& e : edits)
    if (e.key == key) return e.value;
  return "(none)";
}

TEST(Animator, TracksBecomeTheEditsThatSetTheirValues) {
  Animator a =
      animatorOf(readFile((rm::test::sourceDir() / "tests/scenes/anim/linear.yaml").string()));
  const std::vector<SceneEdit> e = a.editsAt(5);
  EXPECT_EQ(editValue(e, "camera.fov"), "45");
  EXPECT_EQ(editValue(e, "object.mandelbulb.iterations"), "6");  // an integer key
  EXPECT_EQ(editValue(e, "lights[0].intensity"), "1.5");         // keys at 0 s and 1 s at 10 fps
  EXPECT_EQ(editValue(e, "camera.position"), "[0, -4, 1]");
  EXPECT_EQ(editValue(a.editsAt(3), "object.mandelbulb.iterations"), "5");  // 5.2 rounded
  EXPECT_EQ(editValue(a.editsAt(3), "camera.fov"), "39");
  EXPECT_NE(e[0].origin.find("animation track 'camera.fov' (t.yaml:13:7) at frame 5"),
            std::string::npos);
  const Scene s = a.sceneAt(5);
  EXPECT_FLOAT_EQ(s.camera.fovDegrees, 45.0f);
  EXPECT_FLOAT_EQ(s.lights[0].radiance.x, 1.5f);
}

TEST(Animator, IntegerListsAreRoundedToo) {
  Animator a = animatorOf(
      "camera: {position: [0, -4, 0], target: [0, 0, 0]}\n"
      "object: {sphere: {radius: 0.2}, repeat: {period: [1, 1, 1], limit: [2, 0, 0]}}\n"
      "animation:\n  frames: 20\n  tracks:\n"
      "    - {key: object.repeat.limit, keys: {0: [2, 0, 0], 19: [0, 3, 0]}}\n");
  EXPECT_EQ(editValue(a.editsAt(5), "object.repeat.limit"), "[1, 1, 0]");  // 1.47, 0.79
  EXPECT_NO_THROW(a.check({0, 5, 10, 19}));
}

TEST(Animator, OrbitAndDollyUseTheScenesTargetAndADollyStopsShortOfEmptySpace) {
  // The camera's target is 5 away, its focus distance 2: the orbit circles the target.
  Animator o = animatorOf(
      "camera: {position: [0, -5, 0], target: [0, 0, 0], focus_distance: 2}\n"
      "object: {sphere: {radius: 1}, translate: [0, 0, 3]}\n"
      "animation:\n  frames: 8\n  camera: {orbit: {}}\n");
  const Vec3d p = o.cameraPosition(2);
  EXPECT_NEAR(p[0], 5.0, 1e-6);
  EXPECT_NEAR(p[1], 0.0, 1e-6);
  // A dolly toward a point in empty space comes near it and holds, without reaching it.
  Animator d = animatorOf(
      "camera: {position: [0, -5, 0], target: [0, 0, 0]}\n"
      "object: {sphere: {radius: 1}, translate: [0, 0, 3]}\n"
      "animation:\n  frames: 400\n  camera: {dolly: {speed: 0.5}}\n");
  EXPECT_NO_THROW(d.check({0, 100, 399}));
  const Vec3d end = d.cameraPosition(399);
  EXPECT_LT(end[1], 0.0);
  EXPECT_GT(end[1], -0.01);
}

TEST(Animator, AValueOutOfRangeAtSomeFrameIsReportedWithTheTrackAndFrame) {
  Animator a =
      animatorOf(animated("  frames: 10\n  tracks:\n    - {key: camera.fov, keys: {0: 90, "
                          "9: 200}}\n"));
  try {
    a.check({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("animation track 'camera.fov' (t.yaml:6:7) at frame 8: "
                                         "error: camera.fov: expected a number greater than 0 and "
                                         "at most 179, got 187.777778"),
              std::string::npos)
        << e.what();
  }
}

TEST(Animator, FramesOfASequenceKeepOneSize) {
  Animator a =
      animatorOf(animated("  frames: 10\n  tracks:\n    - {key: render.width, keys: {0: 32, "
                          "9: 64}}\n"));
  EXPECT_NO_THROW(a.check({0}));
  try {
    a.check({0, 5});
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 5 is 50 x 480 pixels, frame 0 32 x 480; the frames "
                                         "of a sequence have one size"),
              std::string::npos)
        << e.what();
  }
}

TEST(Animator, RotationTracksReachTheirKeysAsTheNodeReadsThem) {
  const std::string text = animated(
      "  frames: 11\n  tracks:\n    - {key: object.rotate, keys: {0: "
      "[0, 0, 0], 10: {axis: [0, 0, 1], angle: 180}}}\n");
  Animator a = animatorOf(text);
  const Scene end = a.sceneAt(10), mid = a.sceneAt(5);
  const Scene ref = parseScene(text, "t.yaml", {{"object.rotate", "[0, 0, 90]", "ref"}});
  for (int i = 0; i < 9; ++i) EXPECT_NEAR((*mid.root.rotate)[i], (*ref.root.rotate)[i], 1e-6) << i;
  EXPECT_NEAR((*end.root.rotate)[0], -1.0f, 1e-6);
}

TEST(Animator, OrbitKeepsItsRadiusAndElevation) {
  Animator a =
      animatorOf(animated("  frames: 40\n  camera: {orbit: {target: [0, 0, 0], radius: 3, "
                          "elevation: 30, turns: 1}}\n"));
  for (int f = 0; f < 40; ++f) {
    const Vec3d p = a.cameraPosition(f);
    EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 3.0, 1e-9);
    EXPECT_NEAR(p[2], 1.5, 1e-9);
  }
  const Vec3d p10 = a.cameraPosition(10);  // a quarter turn from the camera's azimuth (-90)
  EXPECT_NEAR(p10[0], 3.0 * std::cos(3.14159265358979 / 6), 1e-9);
  EXPECT_NEAR(p10[1], 0.0, 1e-9);
}

TEST(Animator, ScaleAwareFlyInNeverEntersTheSurface) {
  const std::string path = (rm::test::sourceDir() / "examples/menger_flyin.yaml").string();
  const std::string text = readFile(path);
  Animator a = animatorOf(text, path);
  double previous = 1e30, first = 0.0;
  for (int f = 0; f < a.frames(); ++f) {
    const Vec3d p = a.cameraPosition(f);
    const std::unique_ptr<CompiledScene> s = compileScene(a.sceneAt(f));
    const double de = distanceAt<float>(s->program, Vec3f(float(p[0]), float(p[1]), float(p[2])));
    EXPECT_GT(de, 0.0) << "frame " << f;
    EXPECT_LT(de, previous) << "frame " << f;  // closer every frame
    // Constant apparent speed: each step is the same fraction of the distance estimate.
    if (f > 0) {
      const Vec3d q = a.cameraPosition(f - 1);
      const double step = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                    (p[2] - q[2]) * (p[2] - q[2]));
      EXPECT_NEAR(step / a.distanceAt(f - 1, q), 0.06, 1e-6) << "frame " << f;
    }
    if (f == 0) first = de;
    previous = de;
  }
  EXPECT_LT(previous, 0.05 * first);  // it got close
}

TEST(Animator, PathKeepsItsMinimumDistanceFromTheSurface) {
  // Waypoints straight through a unit sphere; the path is pushed out to 0.3 from its surface.
  Animator a =
      animatorOf(animated("  frames: 30\n  camera:\n    path: {waypoints: [[-3, 0, 0], [0, "
                          "0, 0.2], [3, 0, 0]], min_distance: 0.3, look_at: [0, 0, 0]}\n"));
  for (int f = 0; f < 30; ++f) {
    const Vec3d p = a.cameraPosition(f);
    EXPECT_GE(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1.0, 0.3 - 1e-4)
        << "frame " << f;
  }
  const Vec3d start = a.cameraPosition(0), end = a.cameraPosition(29);
  EXPECT_NEAR(start[0], -3.0, 1e-9);
  EXPECT_NEAR(end[0], 3.0, 1e-9);
}

TEST(MotionBlur, TheShutterClosesOnTheCameraOfALaterTime) {
  const std::string text =
      readFile((rm::test::sourceDir() / "tests/scenes/anim/linear.yaml").string());
  Animator still = animatorOf(text);
  EXPECT_EQ(still.compiledAt(4)->motionBlur, 0);  // no shutter, no blur
  Animator a = animatorOf(text + "  shutter: 0.5\n");
  const std::unique_ptr<CompiledScene> s = a.compiledAt(4);
  EXPECT_EQ(s->motionBlur, 1);
  EXPECT_FLOAT_EQ(s->camera.position.z, 0.8f);  // z = 0.2 a frame
  EXPECT_FLOAT_EQ(s->shutterClose.position.z, 0.9f);
  // A shutter on an animation whose camera stands still blurs nothing (the image is unchanged).
  Animator b =
      animatorOf(animated("  frames: 10\n  shutter: 1\n  tracks:\n    - {key: camera.fov, "
                          "keys: {0: 30, 9: 40}}\n"));
  EXPECT_EQ(b.compiledAt(3)->motionBlur, 0);
}

// A blurred frame is the average over the shutter: against renders at 16 times spread over it.
TEST(MotionBlur, ABlurredFrameIsTheAverageOverTheShutter) {
  // The camera slides 0.5 a frame past a sphere 4 units away, looking straight ahead.
  const std::string text =
      "render: {width: 32, height: 32, spp: 1}\n"
      "camera: {position: [0, -4, 0], direction: [0, 1, 0], fov: 40}\n"
      "object: {sphere: {radius: 1}}\n"
      "animation:\n  frames: 11\n  shutter: 1\n  tracks:\n"
      "    - {key: camera.position, keys: {0: [-3, -4, 0], 10: [2, -4, 0]}}\n";
  Animator a = animatorOf(text);
  const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 2);
  auto render = [&](std::shared_ptr<CompiledScene> scene, int spp) {
    scene->settings.spp = spp;
    const RenderJob job = wholeImageJob(scene);
    FilmRegion film = filmFor(job);
    cpu->render(job, film);
    return film.displayRgb(1.0f, 2.2f);
  };
  std::shared_ptr<CompiledScene> frame = a.compiledAt(5);
  ASSERT_EQ(frame->motionBlur, 1);
  const std::vector<float> blur = render(frame, 512);
  std::vector<float> mean(blur.size(), 0.0f);
  constexpr int kTimes = 16;
  for (int k = 0; k < kTimes; ++k) {
    char x[32];
    std::snprintf(x, sizeof x, "[%.9g, -4, 0]", -0.5 + 0.5 * (k + 0.5) / kTimes);
    const std::vector<float> img =
        render(compileScene(parseScene(text, "t.yaml", {{"camera.position", x, "t"}})), 32);
    for (size_t i = 0; i < img.size(); ++i) mean[i] += img[i] / kTimes;
  }
  frame->motionBlur = 0;
  const std::vector<float> open = render(frame, 512);
  double blurError = 0, openError = 0;
  for (size_t i = 0; i < mean.size(); ++i) {
    blurError += std::fabs(blur[i] - mean[i]) / static_cast<double>(mean.size());
    openError += std::fabs(open[i] - mean[i]) / static_cast<double>(mean.size());
  }
  std::printf("  mean absolute difference from the average: blurred %.4f, shutter open %.4f\n",
              blurError, openError);
  EXPECT_LT(blurError, 0.01);
  EXPECT_GT(openError, 4.0 * blurError) << "the shutter-open frame is as close as the blurred one";
}

}  // namespace
