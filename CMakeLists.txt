cmake_minimum_required(VERSION 3.25)
project(raymarch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(RAYMARCH_TESTS "Build the tests" ON)
option(RAYMARCH_BENCH "Build the benchmarks (Google Benchmark)" ON)
# The Python package's native module (raymarch._core, nanobind): `pip install .` turns it on
# (pyproject.toml); the libraries are then compiled position-independent to link into it.
option(RAYMARCH_PYTHON "Build the Python module (pip install . does)" OFF)
if(RAYMARCH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
# The CPU instruction set, and so the SIMD packet width (xsimd's best for the target): native
# (this machine, the default for a local build), avx512 (x86-64-v4, 16 lanes), avx2 (x86-64-v3,
# 8 lanes: the baseline for a package meant for other machines), sse4 (x86-64-v2, 4 lanes). The
# width is fixed at build time; README, "Building for other machines".
set(RAYMARCH_ARCH native CACHE STRING "CPU target: native, avx512, avx2 or sse4")
set_property(CACHE RAYMARCH_ARCH PROPERTY STRINGS native avx512 avx2 sse4)
# The CUDA renderer: AUTO builds it when nvcc is found (on PATH, CUDACXX or /usr/local/cuda) and
# this machine has an NVIDIA GPU (a /dev/nvidia0 device), for that GPU (nvcc's native
# architecture), so that nobody waits for device code this machine cannot run; ON builds it
# wherever nvcc is found, for RAYMARCH_CUDA_ARCHITECTURES (the test script and CI do). The
# program runs unchanged without a GPU or driver: the CUDA runtime is linked statically and finds
# the driver when the CUDA backend is first asked for.
set(RAYMARCH_CUDA AUTO CACHE STRING "Build the CUDA renderer: AUTO, ON or OFF")
set_property(CACHE RAYMARCH_CUDA PROPERTY STRINGS AUTO ON OFF)
# With ON (or AUTO where the GPU is not known to nvcc): real code for A100 (sm_80) and H100/H200
# (sm_90), and PTX that later GPUs compile at load time.
set(RAYMARCH_MPI AUTO CACHE STRING "Build cluster rendering with MPI: AUTO, ON or OFF")
set_property(CACHE RAYMARCH_MPI PROPERTY STRINGS AUTO ON OFF)
set(RAYMARCH_CUDA_ARCHITECTURES "" CACHE STRING
    "CUDA architectures of the CUDA renderer (empty: this machine's GPU with AUTO, else 80-real;90-real;90-virtual)")

find_package(OpenMP REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenEXR REQUIRED)

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)
# No implicit fused multiply-adds: the scalar, packet and CUDA instantiations of the kernel must
# round alike (a fused a * b + c in one and not the other changes the last bit, and sphere
# tracing turns last bits into different hits). Kernels fuse explicitly with fma() where it pays.
# (nvcc: --fmad=false, below.)
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
if(RAYMARCH_ARCH STREQUAL "native")
  set(RM_MARCH -march=native)
elseif(RAYMARCH_ARCH STREQUAL "avx512")
  set(RM_MARCH -march=x86-64-v4)
elseif(RAYMARCH_ARCH STREQUAL "avx2")
  set(RM_MARCH -march=x86-64-v3)
elseif(RAYMARCH_ARCH STREQUAL "sse4")
  set(RM_MARCH -march=x86-64-v2)
else()
  message(FATAL_ERROR "RAYMARCH_ARCH must be native, avx512, avx2 or sse4, not ${RAYMARCH_ARCH}")
endif()
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:${RM_MARCH}>)

# Rebuilds (and a second build tree of the same sources) reuse compiled objects where ccache is
# installed.
find_program(RM_CCACHE ccache)
if(RM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RM_CCACHE})
  set(CMAKE_CUDA_COMPILER_LAUNCHER ${RM_CCACHE})
endif()

set(RM_CUDA_WHY_NOT "")
if(RAYMARCH_CUDA STREQUAL "AUTO" AND NOT EXISTS /dev/nvidia0)
  set(RM_CUDA_WHY_NOT "no NVIDIA GPU here")
  message(STATUS "raymarch: no NVIDIA GPU here, so the CUDA renderer is not built "
                 "(-DRAYMARCH_CUDA=ON builds it wherever nvcc is found)")
elseif(NOT RAYMARCH_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX}
     AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(RAYMARCH_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES ${RAYMARCH_CUDA_ARCHITECTURES})
    elseif(RAYMARCH_CUDA STREQUAL "AUTO")
      set(CMAKE_CUDA_ARCHITECTURES native)  # the GPUs of this machine
    else()
      set(CMAKE_CUDA_ARCHITECTURES "80-real;90-real;90-virtual")
    endif()
    set(CMAKE_CUDA_RUNTIME_LIBRARY Static)
    enable_language(CUDA)
    # CMake 3.25 does not know nvcc 12+'s C++20 switch.
    if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
      set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
      set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
    endif()
    set(RM_HAVE_CUDA ON)
  elseif(RAYMARCH_CUDA STREQUAL "ON")
    message(FATAL_ERROR "RAYMARCH_CUDA=ON but no CUDA compiler (nvcc) was found")
  endif()
endif()
if(RM_HAVE_CUDA)
  message(STATUS "raymarch: the CUDA renderer is built (${CMAKE_CUDA_COMPILER}, architectures ${CMAKE_CUDA_ARCHITECTURES})")
else()
  message(STATUS "raymarch: the CUDA renderer is not built (RAYMARCH_CUDA=${RAYMARCH_CUDA}); --backend cuda will say why")
endif()

if(NOT RAYMARCH_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(RM_HAVE_MPI ON)
    message(STATUS "raymarch: cluster rendering with MPI is built (${MPI_CXX_LIBRARY_VERSION_STRING})")
  elseif(RAYMARCH_MPI STREQUAL "ON")
    message(FATAL_ERROR "RAYMARCH_MPI=ON but no MPI was found (apt-get install libopenmpi-dev)")
  endif()
endif()
if(NOT RM_HAVE_MPI)
  message(STATUS "raymarch: cluster rendering is not built (no MPI); mpirun starts separate renders")
endif()

# The default scene is examples/mandelbulb.yaml, compiled in.
file(READ ${CMAKE_SOURCE_DIR}/examples/mandelbulb.yaml RAYMARCH_DEFAULT_SCENE)
configure_file(${CMAKE_SOURCE_DIR}/src/scene/default_scene.cpp.in
               ${CMAKE_BINARY_DIR}/generated/default_scene.cpp @ONLY)

# Libraries, lowest first; a driver (the CLI, tests, benchmarks, later MPI or Python) links the
# ones it needs. See docs/design.md.
find_package(Threads REQUIRED)

# The kernel: code templated on the lane type (src/core, src/sdf, src/render), the same for every
# backend; headers, but for the iteration-program interpreter, compiled once for the CPU's lanes.
add_library(raymarch_kernel STATIC src/sdf/fractals/iteration_program.cpp)
target_include_directories(raymarch_kernel PUBLIC src)

# Decomposition into tasks and the scheduling simulator; knows no backend, needs no OpenMP.
add_library(raymarch_schedule STATIC
  src/schedule/decomposition.cpp
  src/schedule/parallel_for.cpp
  src/schedule/simulator.cpp
)
target_include_directories(raymarch_schedule PUBLIC src)
target_link_libraries(raymarch_schedule PUBLIC Threads::Threads)

# Animation arithmetic: interpolation (splines, quaternions, easing), frame specs and output
# patterns; plain functions that know no scene.
add_library(raymarch_anim STATIC
  src/anim/frames.cpp
  src/anim/interpolate.cpp
)
target_include_directories(raymarch_anim PUBLIC src)

# Scene assets: the store of immutable texels that compiled scenes name by content id, and the
# environment maps (image-based lighting: OpenEXR through OpenEXR, Radiance .hdr through its own
# checked reader, the maps' irradiance) that the parser loads into it.
add_library(raymarch_assets STATIC
  src/assets/texture_store.cpp
  src/assets/environment_map.cpp
  src/assets/radiance_hdr.cpp
)
target_include_directories(raymarch_assets PUBLIC src)
target_link_libraries(raymarch_assets PUBLIC raymarch_kernel PRIVATE OpenEXR::OpenEXR)

# Mandelbulber settings files (.fract) read as scene text: the scene reader's front end for them.
add_library(raymarch_import STATIC
  src/import/fract_file.cpp
  src/import/fract_import.cpp
  src/import/fract_primitives.cpp
  src/import/fract_scene.cpp
  src/import/fract_values.cpp
  src/import/formula_map.cpp
  src/import/formula_names.cpp
  src/import/formulas_basic.cpp
  src/import/formulas_more.cpp
  src/scene/palette.cpp
)
target_include_directories(raymarch_import PUBLIC src)
target_link_libraries(raymarch_import PUBLIC raymarch_kernel)

# Scene files: YAML parsing, overrides, compilation into the flat program.
add_library(raymarch_scene STATIC
  src/scene/input_limits.cpp
  src/scene/yaml_reader.cpp
  src/scene/scene_edits.cpp
  src/scene/parser.cpp
  src/scene/parser_nodes.cpp
  src/scene/parser_fractal.cpp
  src/scene/parser_animation.cpp
  src/scene/fractal_library.cpp
  src/scene/white_balance.cpp
  src/scene/compiler.cpp
  src/scene/overrides.cpp
  src/scene/presets.cpp
  src/scene/scene_text.cpp
  src/scene/fields.cpp
  src/scene/text_outline.cpp
  ${CMAKE_BINARY_DIR}/generated/default_scene.cpp
)
# The text shape's outlines: FreeType reads the font (Debian's libfreetype-dev; loaded at run
# time, src/scene/text_outline.cpp, so only its headers are needed to build).
find_package(Freetype REQUIRED)
target_link_libraries(raymarch_scene PUBLIC raymarch_kernel raymarch_anim raymarch_assets
                      PRIVATE raymarch_import yaml-cpp ${CMAKE_DL_LIBS})
target_include_directories(raymarch_scene PRIVATE ${FREETYPE_INCLUDE_DIRS})

# An animated scene, frame by frame: the edits of its tracks and camera moves, read by the parser.
# Above the scene library (src/animator), as raymarch_anim (src/anim) is below it.
add_library(raymarch_animator STATIC src/animator/animator.cpp)
target_link_libraries(raymarch_animator PUBLIC raymarch_scene)

# The engine: render jobs, the renderer interface, films, task planning, frame sequences.
add_library(raymarch_engine STATIC
  src/engine/film.cpp
  src/engine/job.cpp
  src/engine/renderer.cpp
  src/engine/tasks.cpp
  src/engine/sequence.cpp
  src/engine/field.cpp
  src/engine/assets.cpp
  src/engine/still.cpp
  src/engine/preview.cpp
  src/engine/adaptive.cpp
)
target_link_libraries(raymarch_engine PUBLIC raymarch_kernel raymarch_schedule raymarch_assets)
set_source_files_properties(src/engine/field.cpp PROPERTIES
                            COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")

# Meshes of a scene's surface (marching cubes in streamed bricks) and the files they are written
# to: STL, PLY, OBJ and glTF by our own writers, 3MF by lib3mf.
# lib3mf is loaded at run time when a 3MF file is written (src/mesh/mesh_3mf.cpp: its libraries
# would cost every start of the program); only its headers are needed to build.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED lib3MF)
add_library(raymarch_mesh STATIC
  src/mesh/cube_table.cpp
  src/mesh/mesher.cpp
  src/mesh/sharp.cpp
  src/mesh/mesh_files.cpp
  src/mesh/mesh_3mf.cpp
  src/mesh/mesh_bounds.cpp
)
target_link_libraries(raymarch_mesh PUBLIC raymarch_engine raymarch_scene
                      PRIVATE raymarch_io ${CMAKE_DL_LIBS})
target_include_directories(raymarch_mesh PRIVATE ${LIB3MF_INCLUDE_DIRS})
set_source_files_properties(src/mesh/mesher.cpp PROPERTIES
                            COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")

# The CPU backend (OpenMP threads; scalar and SIMD packet renderers).
add_library(raymarch_cpu STATIC
  src/backends/cpu/cpu_renderer.cpp
  src/backends/cpu/packet_tracer.cpp
)
# GCC 12 warns about the undefined-value intrinsics inside xsimd's AVX-512 code (a false positive).
set_source_files_properties(src/backends/cpu/packet_tracer.cpp
                            src/sdf/fractals/iteration_program.cpp PROPERTIES
                            COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")
target_link_libraries(raymarch_cpu PUBLIC raymarch_engine PRIVATE OpenMP::OpenMP_CXX)

# The GPU renderer's host side (strategies, streams, double buffering, film assembly) over a
# device-runtime interface, and the CPU emulation of a device that tests it without a GPU.
add_library(raymarch_gpu STATIC
  src/backends/gpu/gpu_renderer.cpp
  src/backends/gpu/host_runtime.cpp
)
target_link_libraries(raymarch_gpu PUBLIC raymarch_engine)

# The CUDA device runtime: kernels and CUDA calls (or, without nvcc, a stub that says why not).
if(RM_HAVE_CUDA)
  add_library(raymarch_cuda STATIC src/backends/cuda/cuda_device.cu)
  target_compile_options(raymarch_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
  find_package(CUDAToolkit REQUIRED)
  target_link_libraries(raymarch_cuda PUBLIC raymarch_gpu PRIVATE CUDA::cudart_static)
else()
  add_library(raymarch_cuda STATIC src/backends/cuda/cuda_unavailable.cpp)
  target_link_libraries(raymarch_cuda PUBLIC raymarch_gpu)
  # Why there is no CUDA renderer, for `raymarch info` and --backend cuda.
  if(RAYMARCH_CUDA STREQUAL "OFF")
    target_compile_definitions(raymarch_cuda PRIVATE RM_CUDA_SWITCHED_OFF=1)
  elseif(RM_CUDA_WHY_NOT)
    target_compile_definitions(raymarch_cuda PRIVATE RM_CUDA_NO_GPU=1)
  endif()
endif()

# CPU threads and the GPU on one task queue.
add_library(raymarch_hybrid STATIC src/backends/hybrid/hybrid_renderer.cpp)
target_link_libraries(raymarch_hybrid PUBLIC raymarch_engine)

# Every backend by name: what drivers use to get a renderer.
add_library(raymarch_backends STATIC src/backends/backends.cpp)
target_link_libraries(raymarch_backends PUBLIC raymarch_engine raymarch_gpu
                      PRIVATE raymarch_cpu raymarch_cuda raymarch_hybrid)

# Image and text files: PNG, OpenEXR, atomic writes.
# Cluster rendering: the task protocol, the queue and the workers over a Transport (in-process for
# tests; MPI when built with it).
add_library(raymarch_cluster STATIC
  src/cluster/checkpoint.cpp
  src/cluster/cluster_render.cpp
  src/cluster/local_transport.cpp
  src/cluster/protocol.cpp
  src/cluster/film_columns.cpp
)
target_link_libraries(raymarch_cluster PUBLIC raymarch_engine raymarch_io)
if(RM_HAVE_MPI)
  add_library(raymarch_mpi STATIC src/cluster/mpi_session.cpp)
  target_link_libraries(raymarch_mpi PUBLIC raymarch_cluster PRIVATE MPI::MPI_CXX)
else()
  add_library(raymarch_mpi STATIC src/cluster/mpi_unavailable.cpp)
  target_link_libraries(raymarch_mpi PUBLIC raymarch_cluster)
endif()

add_library(raymarch_io STATIC
  src/io/atomic_file.cpp
  src/io/image_io.cpp
  src/io/png_deflate.cpp
  src/io/exr_info.cpp
  src/io/image_output.cpp
  src/io/render_report.cpp
  src/io/video.cpp
)
find_package(ZLIB REQUIRED)
target_link_libraries(raymarch_io PUBLIC raymarch_engine PRIVATE PNG::PNG ZLIB::ZLIB OpenEXR::OpenEXR
                                                          Threads::Threads)
target_compile_definitions(raymarch_io PRIVATE RAYMARCH_VERSION="${PROJECT_VERSION}")

# The explorer (raymarch explore): the web server (cpp-httplib), its API (nlohmann JSON), the
# frames as JPEG (libturbojpeg) and the page's files compiled in.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB RM_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/explore/web/*)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/generated/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/src/explore/web
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/web_assets.cpp -P ${CMAKE_SOURCE_DIR}/cmake/embed_web.cmake
  DEPENDS ${RM_WEB_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_web.cmake
  COMMENT "Embedding the explorer's page")
add_library(raymarch_explore STATIC
  src/explore/guard.cpp
  src/explore/view_session.cpp
  src/explore/jobs.cpp
  src/explore/api.cpp
  src/explore/server.cpp
  ${CMAKE_BINARY_DIR}/generated/web_assets.cpp
)
target_link_libraries(raymarch_explore PUBLIC raymarch_scene raymarch_import raymarch_animator raymarch_backends
                      raymarch_io nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB PkgConfig::TURBOJPEG yaml-cpp)

add_executable(raymarch
  src/cli/contact_sheet.cpp
  src/cli/frame_selection.cpp
  src/cli/info_command.cpp
  src/cli/main.cpp
  src/cli/outputs.cpp
  src/cli/progress.cpp
  src/cli/render_command.cpp
  src/cli/import_command.cpp
  src/cli/mesh_command.cpp
  src/cli/render_options.cpp
  src/cli/help_format.cpp
  src/cli/render_sequence.cpp
  src/cli/render_still.cpp
  src/cli/resources.cpp
  src/cli/scaling.cpp
  src/cli/schedule_output.cpp
  src/cli/signals.cpp
  src/cli/stats_output.cpp
)
target_link_libraries(raymarch PRIVATE raymarch_scene raymarch_import raymarch_animator raymarch_backends raymarch_io
                      raymarch_mpi raymarch_mesh CLI11::CLI11)
# `raymarch explore` runs the explorer's own program, so that only it loads the web server's
# libraries (cpp-httplib, which Debian builds with OpenSSL and brotli: about 11 million
# instructions at every start); building raymarch builds it too.
add_executable(raymarch-explore src/cli/explore_main.cpp src/cli/explore_command.cpp
                                src/cli/help_format.cpp src/cli/signals.cpp)
target_link_libraries(raymarch-explore PRIVATE raymarch_explore CLI11::CLI11)
add_dependencies(raymarch raymarch-explore)
# One version for --version and the images' metadata: the project's.
target_compile_definitions(raymarch PRIVATE RAYMARCH_VERSION="${PROJECT_VERSION}")

# cmake --install: the program, its documentation and example scenes.
include(GNUInstallDirs)
install(TARGETS raymarch raymarch-explore RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples FILES_MATCHING PATTERN "*.yaml"
        PATTERN "*.hdr" PATTERN "*.sbatch")

# The Python module: one more driver of the engine (src/python/module.cpp), installed into the
# wheel's raymarch/ beside the pure-Python package (python/raymarch/).
if(RAYMARCH_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC src/python/module.cpp)
  target_link_libraries(_core PRIVATE raymarch_scene raymarch_animator raymarch_backends raymarch_io
                        raymarch_mesh yaml-cpp)
  target_compile_definitions(_core PRIVATE RAYMARCH_VERSION="${PROJECT_VERSION}")
  install(TARGETS _core LIBRARY DESTINATION raymarch COMPONENT python)
endif()

if(RAYMARCH_BENCH)
  add_subdirectory(bench)
endif()

if(RAYMARCH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
