// Optimisation switches (Program::features), in their own header so that shape files, which the
// program header includes, can read them in their prepare() hooks. Every renderer honours every
// switch, so a switch changes the speed (and, for some, the picture slightly), never which backend
// draws what.
#pragma once

#include <stdint.h>

namespace rm {

// Optimisations, each switchable (raymarch render --disable ...) so its gain can be measured.
enum Feature : uint32_t {
  kFeatureBounds = 1u << 0,           // bounding regions: fractals skip iterating far away (the
                                      // distance to the region instead). Rays start at the scene
                                      // bound's entry either way: that is exact
  kFeaturePolynomialBulb = 1u << 1,   // trig-free form of the integer-power Mandelbulb
  kFeatureOverRelaxation = 1u << 2,   // over-relaxed sphere tracing with a safe fallback
  kFeatureTetraNormals = 1u << 3,     // 4-sample tetrahedral normals (else 6-sample central)
  kFeatureShadowEarlyExit = 1u << 4,  // hard shadow rays stop at the first blocker
  kFeatureConePrepass = 1u << 5,      // primary rays start where their 4x4 block's cone meets
                                      // a surface (pinhole cameras)
  kFeatureAll = (1u << 6) - 1
};

struct FeatureName {
  const char* name;  // as --disable takes it
  uint32_t bit;
};
inline constexpr FeatureName kFeatureNames[] = {
    {"bounds", kFeatureBounds},
    {"polynomial", kFeaturePolynomialBulb},
    {"relaxation", kFeatureOverRelaxation},
    {"tetra-normals", kFeatureTetraNormals},
    {"shadow-exit", kFeatureShadowEarlyExit},
    {"prepass", kFeatureConePrepass},
};

}  // namespace rm
