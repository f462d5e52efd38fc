// The iteration-program interpreter compiled once for the CPU's scalar and two-packet lanes (its
// header declares these instantiations extern, so no other file compiles them again).
#include "sdf/fractals/iteration_program.h"

#include "core/twin_lanes.h"

namespace rm {

template float IterationProgram::interpret<false, float>(const Vec3<float>&, const float*,
                                                         SurfaceInfo<float>&);
template float IterationProgram::interpret<true, float>(const Vec3<float>&, const float*,
                                                        SurfaceInfo<float>&);
template TwinPack IterationProgram::interpret<false, TwinPack>(const Vec3<TwinPack>&, const float*,
                                                               SurfaceInfo<TwinPack>&);
template TwinPack IterationProgram::interpret<true, TwinPack>(const Vec3<TwinPack>&, const float*,
                                                              SurfaceInfo<TwinPack>&);

}  // namespace rm
