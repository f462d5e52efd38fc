// White balance from a colour temperature (render/display.h), for render.white_balance.
#include "render/display.h"

#include <algorithm>

namespace rm {

Vec3f planckianRgb(float kelvin) {
  const double t = std::clamp(static_cast<double>(kelvin), 1667.0, 25000.0);
  const double t2 = t * t, t3 = t2 * t;
  // Kim, Kim, Lee, Kang, "Design of advanced color temperature control system for HDTV
  // applications", Journal of the Korean Physical Society 41(6), 2002.
  const double x = t <= 4000.0 ? -0.2661239e9 / t3 - 0.2343589e6 / t2 + 0.8776956e3 / t + 0.179910
                               : -3.0258469e9 / t3 + 2.1070379e6 / t2 + 0.2226347e3 / t + 0.240390;
  const double x2 = x * x, x3 = x2 * x;
  const double y = t <= 2222.0   ? -1.1063814 * x3 - 1.34811020 * x2 + 2.18555832 * x - 0.20219683
                   : t <= 4000.0 ? -0.9549476 * x3 - 1.37418593 * x2 + 2.09137015 * x - 0.16748867
                                 : 3.0817580 * x3 - 5.87338670 * x2 + 3.75112997 * x - 0.37001483;
  const double X = x / y, Y = 1.0, Z = (1.0 - x - y) / y;
  // XYZ -> linear sRGB (IEC 61966-2-1, D65).
  const double r = 3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z;
  const double g = -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z;
  const double b = 0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z;
  return Vec3f(static_cast<float>(std::max(r, 1e-4) / g), 1.0f,
               static_cast<float>(std::max(b, 1e-4) / g));
}

Vec3f whiteBalanceGains(float kelvin) {
  // Relative to D65's own locus point, so that 6504 K is (about) no change.
  const Vec3f light = planckianRgb(kelvin), d65 = planckianRgb(6504.0f);
  return Vec3f(d65.x / light.x, 1.0f, d65.z / light.z);
}

}  // namespace rm
