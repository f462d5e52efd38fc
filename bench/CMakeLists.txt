find_package(benchmark REQUIRED)
add_executable(raymarch_bench de_bench.cpp)
target_link_libraries(raymarch_bench PRIVATE raymarch_scene benchmark::benchmark)

# SIMD library comparison (xsimd, std::experimental::simd, optionally Highway) on the same
# distance-estimator templates; see docs/PERFORMANCE.md.
add_executable(raymarch_lanes_bench lanes_bench.cpp)
target_link_libraries(raymarch_lanes_bench PRIVATE raymarch_scene benchmark::benchmark)
# GCC 12 false positive in its own AVX-512 headers (_mm512_undefined_ps self-initialises; GCC bug
# 105593), raised hundreds of times once the kernels are instantiated on 512-bit packets.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(raymarch_lanes_bench PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
endif()
find_package(hwy CONFIG QUIET)
if(hwy_FOUND)
  target_link_libraries(raymarch_lanes_bench PRIVATE hwy::hwy)
  target_compile_definitions(raymarch_lanes_bench PRIVATE RM_BENCH_HWY=1)
endif()

# Peak floating-point rate: independent FMA chains on 512- and 256-bit vectors, 1 and 2 threads.
add_executable(raymarch_peak_bench peak_bench.cpp)
target_link_libraries(raymarch_peak_bench PRIVATE Threads::Threads)

# In-render estimator throughput against the estimator alone on the same points.
add_executable(raymarch_overhead_bench overhead_bench.cpp)
target_link_libraries(raymarch_overhead_bench PRIVATE raymarch_scene raymarch_backends)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(raymarch_overhead_bench PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
endif()

# Scheduling study: per-tile cost map on one thread, the strategies' task lists priced from it,
# the list-scheduling simulator validated against real 1- and 2-thread renders, then P up to 1024.
add_executable(raymarch_schedule_sim schedule_sim.cpp)
target_link_libraries(raymarch_schedule_sim PRIVATE raymarch_scene raymarch_backends raymarch_io)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(raymarch_schedule_sim PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
endif()

# GPU timing table for scripts/gpu-check.sh (also runs on the CPU emulation of the device).
add_executable(raymarch_gpu_bench gpu_bench.cpp)
target_link_libraries(raymarch_gpu_bench PRIVATE raymarch_scene raymarch_backends raymarch_io
                      CLI11::CLI11)

# Predicted cluster scaling with the simulator's network model (docs/cluster.md).
add_executable(raymarch_cluster_sim cluster_sim.cpp)
target_link_libraries(raymarch_cluster_sim PRIVATE raymarch_scene raymarch_backends raymarch_io)

# The PNG encode: raymarch's writer against libpng's defaults on the same pixels.
add_executable(raymarch_png_bench png_bench.cpp)
target_link_libraries(raymarch_png_bench PRIVATE raymarch_io PNG::PNG)
