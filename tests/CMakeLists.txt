find_package(GTest REQUIRED)
add_executable(raymarch_tests
  smoke_test.cpp
  math_test.cpp
  sampling_test.cpp
  sdf_test.cpp
  fractal_bound_test.cpp
  reference_mode_test.cpp
  parser_test.cpp
  palette_test.cpp
  render_test.cpp
  effects_test.cpp
  passes_test.cpp
  environment_test.cpp
  io_test.cpp
  schedule_test.cpp
  engine_test.cpp
  conformance_test.cpp
  adaptive_test.cpp
  lane_store_test.cpp
  gpu_test.cpp
  anim_test.cpp
  cluster_test.cpp
  preview_test.cpp
  flop_count_test.cpp
  explore_guard_test.cpp
  explore_test.cpp
  fract_import_test.cpp
  mandelbulber_formulas_a_test.cpp
  mandelbulber_formulas_b_test.cpp
  mandelbulber_formulas_b_more_test.cpp
  mandelbulber_files_test.cpp
  mesh_test.cpp
  mesh_files_test.cpp
  solids_test.cpp
  operators_test.cpp
  shapes2d_test.cpp
)
target_link_libraries(raymarch_tests PRIVATE ZLIB::ZLIB raymarch_scene raymarch_animator raymarch_cluster raymarch_backends raymarch_cpu
                      raymarch_gpu raymarch_hybrid raymarch_io raymarch_explore raymarch_assets raymarch_mesh OpenEXR::OpenEXR GTest::gtest_main)
target_compile_definitions(raymarch_tests PRIVATE RAYMARCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# GCC 12 false positive in its own AVX-512 headers once the kernels run on 512-bit packets (as in
# src/backends/cpu/packet_tracer.cpp).
set_source_files_properties(conformance_test.cpp palette_test.cpp PROPERTIES
                            COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")
include(GoogleTest)
# Every test has a label (ctest -L LABEL): unit; conformance (every lane type and renderer held to
# the per-pixel pipeline, tests/conformance_test.cpp); reference (whole renders of the examples
# against tests/reference, tests/render_test.cpp); cli (the command line); mpi (under mpirun);
# python (the Python package's pytest suite); format (the format check). `ctest --preset fast`
# (CMakePresets.json) runs unit, cli, reference and format, all but the slow ones.
set(RM_CONFORMANCE_TESTS "LaneConformance/*:*/RendererConformance.*")
set(RM_REFERENCE_TESTS
    "Examples.*:Examples/ExampleRender.*:Examples/ReferenceMode.*:ReferenceModeBounds.*:Reproducibility.*:SoftShadows.*")
gtest_discover_tests(raymarch_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     TEST_FILTER "-${RM_CONFORMANCE_TESTS}:${RM_REFERENCE_TESTS}"
                     PROPERTIES LABELS unit)
gtest_discover_tests(raymarch_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     TEST_FILTER "${RM_CONFORMANCE_TESTS}" PROPERTIES LABELS conformance)
gtest_discover_tests(raymarch_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     TEST_FILTER "${RM_REFERENCE_TESTS}" PROPERTIES LABELS reference)

# Command-line tests (Cli*): tiny renders, so they are fast. PASS_REGULAR_EXPRESSION ignores the
# exit code, so each behaviour has an exit-code test and an output test.
set(RM_CLI_GOOD ${CMAKE_SOURCE_DIR}/examples/mandelbulb.yaml)
set(RM_CLI_BAD ${CMAKE_SOURCE_DIR}/tests/scenes/bad/fov_zero.yaml)
set(RM_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
set(RM_CLI_TINY --width 8 --height 8 --spp 1 --threads 1 -q)

add_test(NAME CliValidateGood COMMAND raymarch validate ${RM_CLI_GOOD})
add_test(NAME CliValidateGoodSaysOk COMMAND raymarch validate ${RM_CLI_GOOD})
set_tests_properties(CliValidateGoodSaysOk PROPERTIES PASS_REGULAR_EXPRESSION "mandelbulb\\.yaml: ok")
add_test(NAME CliValidateBad COMMAND raymarch validate ${RM_CLI_BAD})
set_tests_properties(CliValidateBad PROPERTIES WILL_FAIL TRUE)
add_test(NAME CliValidateBadNamesFileLineColumn COMMAND raymarch validate ${RM_CLI_BAD})
set_tests_properties(CliValidateBadNamesFileLineColumn PROPERTIES PASS_REGULAR_EXPRESSION
  "tests/scenes/bad/fov_zero\\.yaml:3:8: error: camera\\.fov: expected a number greater than 0")
# One bad file among good ones: still a failure, and the good one is still reported ok.
add_test(NAME CliValidateGoodAndBad COMMAND raymarch validate ${RM_CLI_GOOD} ${RM_CLI_BAD})
set_tests_properties(CliValidateGoodAndBad PROPERTIES WILL_FAIL TRUE)
add_test(NAME CliValidateGoodAndBadReportsBoth COMMAND raymarch validate ${RM_CLI_BAD} ${RM_CLI_GOOD})
set_tests_properties(CliValidateGoodAndBadReportsBoth PROPERTIES PASS_REGULAR_EXPRESSION
  "fov_zero\\.yaml:3:8: error.*mandelbulb\\.yaml: ok|mandelbulb\\.yaml: ok.*fov_zero\\.yaml:3:8: error")
add_test(NAME CliValidateNoFiles COMMAND raymarch validate)
set_tests_properties(CliValidateNoFiles PROPERTIES WILL_FAIL TRUE)

add_test(NAME CliHelp COMMAND raymarch --help)
add_test(NAME CliHelpListsCommands COMMAND raymarch --help)
set_tests_properties(CliHelpListsCommands PROPERTIES PASS_REGULAR_EXPRESSION
  "--help.*render.*validate")
add_test(NAME CliRenderHelp COMMAND raymarch render --help)
add_test(NAME CliRenderHelpListsOptions COMMAND raymarch render --help)
set_tests_properties(CliRenderHelpListsOptions PROPERTIES PASS_REGULAR_EXPRESSION
  "Scene and output:.*--output PATH.*\\.png.*\\.exr.*Size and quality:.*--width N.*--height N.*--spp N.*--max-steps N.*--seed N.*--exposure FLOAT.*Image contents:.*--bit-depth.*Animation:.*--frames SPEC.*Backends and parallelism:.*--threads N.*Diagnostics:.*--quiet.*--stats.*--stats-json PATH")
add_test(NAME CliNoSubcommand COMMAND raymarch)
set_tests_properties(CliNoSubcommand PROPERTIES WILL_FAIL TRUE)

# Renders write under a fresh cli-out/.
add_test(NAME CliOutClean COMMAND ${CMAKE_COMMAND} -E rm -rf ${RM_CLI_OUT})
add_test(NAME CliOutMake COMMAND ${CMAKE_COMMAND} -E make_directory ${RM_CLI_OUT})
set_tests_properties(CliOutClean CliOutMake PROPERTIES FIXTURES_SETUP CliOut)
set_tests_properties(CliOutMake PROPERTIES DEPENDS CliOutClean)

# A tiny render works and writes its file (so the "no file" checks below can see one).
add_test(NAME CliRenderTinyPng COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} -o ${RM_CLI_OUT}/tiny.png)
add_test(NAME CliRenderTinyExr COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} -o ${RM_CLI_OUT}/tiny.exr)
add_test(NAME CliRenderTinyWroteFiles
  COMMAND ${CMAKE_COMMAND} -E sha256sum ${RM_CLI_OUT}/tiny.png ${RM_CLI_OUT}/tiny.exr)
set_tests_properties(CliRenderTinyPng CliRenderTinyExr PROPERTIES FIXTURES_SETUP CliTiny)
set_tests_properties(CliRenderTinyWroteFiles PROPERTIES FIXTURES_REQUIRED "CliOut;CliTiny")

# Passes: an EXR with them.
add_test(NAME CliRenderPassesExr
  COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} --passes -o ${RM_CLI_OUT}/passes.exr)
set_tests_properties(CliRenderPassesExr PROPERTIES FIXTURES_REQUIRED CliOut)
# Passes on the emulated GPU: the same EXR layers as on the CPU.
add_test(NAME CliRenderPassesOnGpu
  COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} --passes --backend cuda-emulated
          -o ${RM_CLI_OUT}/passes-gpu.exr)
set_tests_properties(CliRenderPassesOnGpu PROPERTIES FIXTURES_REQUIRED CliOut)
add_test(NAME CliRenderPassesPngNote
  COMMAND raymarch render ${RM_CLI_GOOD} --width 8 --height 8 --spp 1 --threads 1 --passes
          -o ${RM_CLI_OUT}/passes.png)
set_tests_properties(CliRenderPassesPngNote PROPERTIES FIXTURES_REQUIRED CliOut
  PASS_REGULAR_EXPRESSION "render passes are written as EXR layers; '[^']*passes\\.png' is not an EXR")

# Adaptive sampling: its statistics, its note when spp is below its first round, its refusal in a
# frame sequence.
set(RM_CLI_DOF ${CMAKE_SOURCE_DIR}/examples/depth_of_field.yaml)
add_test(NAME CliRenderAdaptiveStats
  COMMAND raymarch render ${RM_CLI_DOF} --width 32 --height 16 --spp 32 --threads 1 --stats
          --set render.adaptive=0.02 -o ${RM_CLI_OUT}/adaptive.png)
set_tests_properties(CliRenderAdaptiveStats PROPERTIES FIXTURES_REQUIRED CliOut
  PASS_REGULAR_EXPRESSION "adaptive +[0-9.]+ samples per pixel on average \\(fewest 8, most [0-9]+\\), [0-9]+ rounds, noise target 0\\.02")
add_test(NAME CliRenderAdaptiveFewSamplesNote
  COMMAND raymarch render ${RM_CLI_DOF} --width 8 --height 8 --spp 4 --threads 1
          --set render.adaptive=true -o ${RM_CLI_OUT}/adaptive-few.png)
set_tests_properties(CliRenderAdaptiveFewSamplesNote PROPERTIES FIXTURES_REQUIRED CliOut
  PASS_REGULAR_EXPRESSION "render\\.adaptive starts with 8 samples per pixel; with spp 4 every pixel gets all 4")
add_test(NAME CliRenderAdaptiveFramesRefused
  COMMAND raymarch render ${CMAKE_SOURCE_DIR}/examples/dof_focus_pull.yaml --width 8 --height 8
          --spp 16 --threads 1 --frames 0-0
          --set render.adaptive=true -o "${RM_CLI_OUT}/adaptive-####.png")
set_tests_properties(CliRenderAdaptiveFramesRefused PROPERTIES FIXTURES_REQUIRED CliOut
  PASS_REGULAR_EXPRESSION "adaptive sampling is for stills")
add_test(NAME CliRenderAdaptiveFramesFail
  COMMAND raymarch render ${CMAKE_SOURCE_DIR}/examples/dof_focus_pull.yaml --width 8 --height 8
          --spp 16 --threads 1 --frames 0-0
          --set render.adaptive=true -o "${RM_CLI_OUT}/adaptive-####.png")
set_tests_properties(CliRenderAdaptiveFramesFail PROPERTIES FIXTURES_REQUIRED CliOut WILL_FAIL TRUE)

# An output in a directory that does not exist: a clear message, and no file or directory made.
add_test(NAME CliRenderMissingDirectory
  COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} -o ${RM_CLI_OUT}/missing/out.png)
set_tests_properties(CliRenderMissingDirectory PROPERTIES WILL_FAIL TRUE)
add_test(NAME CliRenderMissingDirectoryMessage
  COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} -o ${RM_CLI_OUT}/missing/out.png)
set_tests_properties(CliRenderMissingDirectoryMessage PROPERTIES PASS_REGULAR_EXPRESSION
  "raymarch: cannot write '[^']*missing/out\\.png': the directory '[^']*missing' does not exist")
add_test(NAME CliRenderMissingDirectoryLeavesNoFile
  COMMAND ${CMAKE_COMMAND} -E sha256sum ${RM_CLI_OUT}/missing/out.png)
set_tests_properties(CliRenderMissingDirectory CliRenderMissingDirectoryMessage PROPERTIES
  FIXTURES_SETUP CliMissing)
add_test(NAME CliRenderMissingDirectoryMakesNoDirectory
  COMMAND ${CMAKE_COMMAND} -E chdir ${RM_CLI_OUT}/missing ${CMAKE_COMMAND} -E true)
set_tests_properties(CliRenderMissingDirectoryLeavesNoFile CliRenderMissingDirectoryMakesNoDirectory
  PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED "CliOut;CliMissing")

# An unknown output extension fails before rendering: the render asked for would take minutes,
# the test allows seconds.
set(RM_CLI_BIG --width 2048 --height 2048 --spp 256 --threads 1 -q)
add_test(NAME CliRenderUnknownExtension
  COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_BIG} -o ${RM_CLI_OUT}/out.bmp)
set_tests_properties(CliRenderUnknownExtension PROPERTIES WILL_FAIL TRUE TIMEOUT 20)
add_test(NAME CliRenderUnknownExtensionMessage
  COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_BIG} -o ${RM_CLI_OUT}/out.bmp)
set_tests_properties(CliRenderUnknownExtensionMessage PROPERTIES TIMEOUT 20 PASS_REGULAR_EXPRESSION
  "cannot write '[^']*out\\.bmp': unknown image type '\\.bmp' \\(expected \\.png or \\.exr\\)")
add_test(NAME CliRenderUnknownExtensionLeavesNoFile
  COMMAND ${CMAKE_COMMAND} -E sha256sum ${RM_CLI_OUT}/out.bmp)
set_tests_properties(CliRenderUnknownExtension CliRenderUnknownExtensionMessage PROPERTIES
  FIXTURES_SETUP CliBmp)
set_tests_properties(CliRenderUnknownExtensionLeavesNoFile PROPERTIES WILL_FAIL TRUE
  FIXTURES_REQUIRED "CliOut;CliBmp")

# A bad scene fails the render with its position.
add_test(NAME CliRenderBadScene
  COMMAND raymarch render ${RM_CLI_BAD} ${RM_CLI_TINY} -o ${RM_CLI_OUT}/bad.png)
set_tests_properties(CliRenderBadScene PROPERTIES PASS_REGULAR_EXPRESSION "fov_zero\\.yaml:3:8: error")

set_tests_properties(
  CliRenderTinyPng CliRenderTinyExr CliRenderMissingDirectory CliRenderMissingDirectoryMessage
  CliRenderUnknownExtension CliRenderUnknownExtensionMessage CliRenderBadScene
  PROPERTIES FIXTURES_REQUIRED CliOut)

# --stats prints the counters; --stats-json writes them with the documented keys.
add_test(NAME CliRenderStats COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY} --stats
  -o ${RM_CLI_OUT}/stats.png --stats-json ${RM_CLI_OUT}/stats.json)
set_tests_properties(CliRenderStats PROPERTIES FIXTURES_SETUP CliStats FIXTURES_REQUIRED CliOut
  PASS_REGULAR_EXPRESSION
  "render time .* s on 1 threads.*Mpixel/s.*DE evaluations .*primary.*shadow.*normal.*steps per pixel")
add_test(NAME CliRenderStatsJsonKeys COMMAND ${CMAKE_COMMAND} -E cat ${RM_CLI_OUT}/stats.json)
set_tests_properties(CliRenderStatsJsonKeys PROPERTIES FIXTURES_REQUIRED "CliOut;CliStats"
  PASS_REGULAR_EXPRESSION
  "\"render_seconds\": [0-9.]+,.*\"pixels\": 64,.*\"de_evaluations\": {.*\"total\": [1-9][0-9]*,.*\"primary\": [1-9][0-9]*,.*\"shadow\": [0-9]+,.*\"normal\": [1-9][0-9]*,.*\"steps_per_pixel\": [0-9]+\\.[0-9]+")

# Decomposition outputs: the split overlay, per-task CSV and timeline are written.
add_test(NAME CliRenderDecomposeOutputs COMMAND raymarch render ${RM_CLI_GOOD} --width 48 --height 40
  --spp 1 --threads 2 -q --decompose recursive --split 2 -o ${RM_CLI_OUT}/dec.png
  --show-splits ${RM_CLI_OUT}/dec-splits.png --tile-times ${RM_CLI_OUT}/dec.csv
  --timeline ${RM_CLI_OUT}/dec-timeline.png)
set_tests_properties(CliRenderDecomposeOutputs PROPERTIES FIXTURES_SETUP CliDecompose
  FIXTURES_REQUIRED CliOut)
add_test(NAME CliRenderDecomposeCsv COMMAND ${CMAKE_COMMAND} -E cat ${RM_CLI_OUT}/dec.csv)
set_tests_properties(CliRenderDecomposeCsv PROPERTIES FIXTURES_REQUIRED "CliOut;CliDecompose"
  PASS_REGULAR_EXPRESSION
  "^task,x0,y0,x1,y1,pixels,estimate,seconds,start,end,worker,evaluations\n0,0,0,[0-9]+,[0-9]+,[0-9]+,[0-9.e+-]+,[0-9.]+,")
add_test(NAME CliRenderDecomposeImages COMMAND ${CMAKE_COMMAND} -E sha256sum
  ${RM_CLI_OUT}/dec-splits.png ${RM_CLI_OUT}/dec-timeline.png)
set_tests_properties(CliRenderDecomposeImages PROPERTIES FIXTURES_REQUIRED "CliOut;CliDecompose")
add_test(NAME CliRenderDecomposeUnknown COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY}
  --decompose magic -o ${RM_CLI_OUT}/dec-bad.png)
set_tests_properties(CliRenderDecomposeUnknown PROPERTIES WILL_FAIL TRUE)

# bench scaling: the strong and weak scaling study on a tiny image writes its CSV.
add_test(NAME CliBenchScaling COMMAND raymarch bench scaling --width 32 --height 32 --threads-max 2
  --repeat 1 --strategies dynamic --quiet --csv ${RM_CLI_OUT}/scaling.csv)
set_tests_properties(CliBenchScaling PROPERTIES TIMEOUT 10 FIXTURES_SETUP CliScaling
  FIXTURES_REQUIRED CliOut PASS_REGULAR_EXPRESSION "strong scaling.*weak scaling.*serial fraction")
add_test(NAME CliBenchScalingCsv COMMAND ${CMAKE_COMMAND} -E cat ${RM_CLI_OUT}/scaling.csv)
set_tests_properties(CliBenchScalingCsv PROPERTIES FIXTURES_REQUIRED "CliOut;CliScaling"
  PASS_REGULAR_EXPRESSION
  "^study,strategy,threads,width,height,seconds,speedup,efficiency_percent,karp_flatt_serial_fraction,amdahl_bound\n(strong|weak),dynamic,")

# Backends: the scalar reference renderer writes the same PNG bytes as the default packet renderer,
# and the statistics name the backend that ran.
add_test(NAME CliRenderBackendScalar COMMAND raymarch render ${RM_CLI_GOOD} --width 40 --height 30
  --spp 2 --threads 2 -q --backend cpu-scalar -o ${RM_CLI_OUT}/scalar.png
  --stats-json ${RM_CLI_OUT}/scalar.json)
add_test(NAME CliRenderBackendPacket COMMAND raymarch render ${RM_CLI_GOOD} --width 40 --height 30
  --spp 2 --threads 2 -q -o ${RM_CLI_OUT}/packet.png)
set_tests_properties(CliRenderBackendScalar CliRenderBackendPacket PROPERTIES
  FIXTURES_SETUP CliBackends FIXTURES_REQUIRED CliOut)
add_test(NAME CliRenderBackendsWriteTheSameBytes COMMAND ${CMAKE_COMMAND} -E compare_files
  ${RM_CLI_OUT}/scalar.png ${RM_CLI_OUT}/packet.png)
add_test(NAME CliRenderBackendInStats COMMAND ${CMAKE_COMMAND} -E cat ${RM_CLI_OUT}/scalar.json)
set_tests_properties(CliRenderBackendInStats PROPERTIES PASS_REGULAR_EXPRESSION
  "\"backend\": \"cpu-scalar\",.*\"simd_width\": 1,")
set_tests_properties(CliRenderBackendsWriteTheSameBytes CliRenderBackendInStats PROPERTIES
  FIXTURES_REQUIRED "CliOut;CliBackends")
add_test(NAME CliRenderBackendUnknown COMMAND raymarch render ${RM_CLI_GOOD} ${RM_CLI_TINY}
  --backend magic -o ${RM_CLI_OUT}/magic.png)
set_tests_properties(CliRenderBackendUnknown PROPERTIES WILL_FAIL TRUE)

# The tree follows .clang-format (clang-format 14, Debian 12's): run
#   clang-format -i $(git ls-files 'src/*.h' 'src/*.cpp' 'src/*.cu' 'tests/*.h' 'tests/*.cpp' 'bench/*.h' 'bench/*.cpp')
# after editing. Skipped where clang-format is not installed.
find_program(RM_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(RM_CLANG_FORMAT)
  file(GLOB_RECURSE RM_FORMATTED CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/src/*.h ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/src/*.cu
       ${CMAKE_SOURCE_DIR}/tests/*.h ${CMAKE_SOURCE_DIR}/tests/*.cpp
       ${CMAKE_SOURCE_DIR}/bench/*.h ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  add_test(NAME FormatCheck COMMAND ${RM_CLANG_FORMAT} --dry-run --Werror ${RM_FORMATTED})
endif()

# Behaviours that need a shell (pipes, signals, links): tests/cli_behaviour.sh, one case each.
foreach(case set_values shorthands aspect_scale_preview progress_json stdin_stdout output_conflicts
        output_directories long_names_and_links signals signals_while_writing full_disk memory
        commands alpha validate_hostile truncated_map gpu_backends animation_frame_is_a_still
        sequence_resume frames_errors video_and_contact_sheet progressive_interrupt progress_plain
        slurm_array disk_full_each_output same_output_twice
        signals_while_reading shared_directory_two_hosts exr_info_half_depth
        timeline_axes explore_options mandelbulber_files mesh_command)
  add_test(NAME CliBehaviour.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_behaviour.sh
           $<TARGET_FILE:raymarch> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-behaviour ${case})
  set_tests_properties(CliBehaviour.${case} PROPERTIES TIMEOUT 60)
  # Sanitizer builds render many times slower: the long cases render smaller frames there.
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set_tests_properties(CliBehaviour.${case} PROPERTIES ENVIRONMENT "RM_SLOW_BUILD=1")
  endif()
endforeach()
set_tests_properties(CliBehaviour.sequence_resume CliBehaviour.video_and_contact_sheet
                     CliBehaviour.signals_while_writing PROPERTIES TIMEOUT 240)
# How CUDA was configured, so that `info`'s reason for its absence can be checked.
set_property(TEST CliBehaviour.commands APPEND PROPERTY ENVIRONMENT
             "RM_CUDA_SETTING=${RAYMARCH_CUDA};RM_HAVE_CUDA=${RM_HAVE_CUDA};RM_CUDA_NO_GPU=${RM_CUDA_WHY_NOT}")

# Cluster renders under mpirun (tests/mpi_behaviour.sh), when MPI is built and mpirun is there.
find_program(RM_MPIRUN NAMES mpirun)
if(RM_HAVE_MPI AND RM_MPIRUN)
  # Compares two EXR files' pixels (their headers name the backend).
  add_executable(exr_same_pixels exr_same_pixels.cpp)
  target_link_libraries(exr_same_pixels PRIVATE OpenEXR::OpenEXR)
  foreach(case images maps_and_passes stats adaptive errors sequence resume signals netns kill_worker)
    add_test(NAME CliMpi.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_behaviour.sh
             $<TARGET_FILE:raymarch> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi-behaviour ${case})
    set_tests_properties(CliMpi.${case} PROPERTIES
                         ENVIRONMENT "RM_EXR_SAME_PIXELS=$<TARGET_FILE:exr_same_pixels>")
    set_tests_properties(CliMpi.${case} PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
  endforeach()
endif()

# --alpha on a scene whose sky is an environment map: refused by the presets, naming the option.
add_test(NAME CliAlphaWithEnvironmentMapMessage
  COMMAND raymarch render ${CMAKE_SOURCE_DIR}/examples/studio.yaml ${RM_CLI_TINY} --alpha
          -o ${RM_CLI_OUT}/alpha-map.png)
set_tests_properties(CliAlphaWithEnvironmentMapMessage PROPERTIES FIXTURES_REQUIRED CliOut
  PASS_REGULAR_EXPRESSION "--alpha: error: the sky of a scene with an environment map")

# The Python package's tests (python/tests, pytest) against the package installed in build/venv,
# which scripts/test.sh makes and installs (`pip install .`) before it runs this; skipped without
# the virtual environment.
add_test(NAME Python.pytest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_tests.sh
         ${CMAKE_BINARY_DIR}/venv $<TARGET_FILE:raymarch>)
set_tests_properties(Python.pytest PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900
                     WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Every shell command of README.md and docs/*.md, run as written in a scratch copy of the
# repository (tests/doc_commands.py says how a block may ask for small sizes and the like). The
# blocks that use the Python package run with the python label, after scripts/test.sh has
# installed it. Not in the sanitizer build, whose binary has no MPI and renders at -O0.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME DocCommands COMMAND ${Python3_EXECUTABLE}
             ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.py --source ${CMAKE_SOURCE_DIR}
             --build ${CMAKE_BINARY_DIR} --raymarch $<TARGET_FILE:raymarch> --no-python)
    set_tests_properties(DocCommands PROPERTIES TIMEOUT 900)
    add_test(NAME Python.docCommands COMMAND ${Python3_EXECUTABLE}
             ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.py --source ${CMAKE_SOURCE_DIR}
             --build ${CMAKE_BINARY_DIR} --raymarch $<TARGET_FILE:raymarch> --python-only)
    set_tests_properties(Python.docCommands PROPERTIES LABELS python SKIP_RETURN_CODE 77
                         TIMEOUT 300)
  endif()
endif()

# The explorer: its server through the HTTP API (the guards, files, limits, the final render's
# bytes; in the sanitizer build too), and its page in headless Chromium (skipped where chromium,
# chromedriver or selenium are missing; not in the sanitizer build, too slow for the page).
find_package(Python3 COMPONENTS Interpreter)
add_test(NAME ExplorerApi COMMAND ${Python3_EXECUTABLE}
         ${CMAKE_CURRENT_SOURCE_DIR}/explorer_api_test.py $<TARGET_FILE:raymarch> ${CMAKE_SOURCE_DIR})
set_tests_properties(ExplorerApi PROPERTIES TIMEOUT 300)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_tests_properties(ExplorerApi PROPERTIES ENVIRONMENT "RM_SLOW_BUILD=1")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/explorer_browser_test.py)
    add_test(NAME ExplorerBrowser COMMAND /usr/bin/python3
             ${CMAKE_CURRENT_SOURCE_DIR}/explorer_browser_test.py $<TARGET_FILE:raymarch>
             ${CMAKE_SOURCE_DIR})
    set_tests_properties(ExplorerBrowser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
  endif()
endif()

# The labels of the tests above: mpi (CliMpi.*), format (FormatCheck), docs (DocCommands), python
# (set above) and cli (the rest). The GoogleTest cases have theirs from gtest_discover_tests.
get_property(RM_TESTS DIRECTORY PROPERTY TESTS)
foreach(test ${RM_TESTS})
  if(test MATCHES "^CliMpi\\.")
    set_tests_properties(${test} PROPERTIES LABELS mpi)
  elseif(test STREQUAL "FormatCheck")
    set_tests_properties(${test} PROPERTIES LABELS format)
  elseif(test STREQUAL "DocCommands")
    set_tests_properties(${test} PROPERTIES LABELS docs)
  elseif(NOT test MATCHES "^Python\\.")
    set_tests_properties(${test} PROPERTIES LABELS cli)
  endif()
endforeach()

