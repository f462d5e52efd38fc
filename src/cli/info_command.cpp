#include "cli/info_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "backends/backends.h"
#include "backends/cuda/cuda_device.h"
#include "io/exr_info.h"
#include "scene/fractal_library.h"

namespace rm::cli {
namespace {

std::string cudaVersion(int v) {
  if (v <= 0) return "none";
  return std::to_string(v / 1000) + "." + std::to_string(v % 1000 / 10);
}

}  // namespace

CLI::App* InfoCommand::add(CLI::App& app) {
  app_ = app.add_subcommand(
      "info", "Show the CPU, the CUDA devices and driver, and which backends can run here");
  app_->add_flag("--formulas", formulas_,
                 "List the named fractal formulas (fractal: {formula: NAME}) instead");
  app_->add_option("file", file_,
                   "An OpenEXR image: list its channels (by layer, with their types) and its "
                   "metadata instead")
      ->type_name("FILE");
  return app_;
}

int InfoCommand::run() {
  if (!file_.empty()) {
    std::fputs(io::describeExr(file_).c_str(), stdout);
    return 0;
  }
  if (formulas_) {
    std::printf("Named fractal formulas (scene files: fractal: {formula: NAME}):\n");
    for (const FractalFormula& f : fractalFormulas())
      std::printf("  %-24s %s\n  %-24s (%s)\n", f.name, f.description, "", f.source);
    return 0;
  }
  std::printf("raymarch %s\n\n", RAYMARCH_VERSION);
  const CpuInfo cpu = cpuInfo();
  std::printf("CPU      %s\n", cpu.model.empty() ? "(model unknown)" : cpu.model.c_str());
  std::printf("         %d hardware threads; SIMD %s, %d pixels traced together\n", cpu.threads,
              cpu.simd.c_str(), cpu.packetLanes);

  const gpu::CudaStatus& cuda = gpu::cudaStatus();
  if (!cuda.compiled) {
    std::printf("CUDA     not built: %s\n", cuda.whyNone.c_str());
  } else {
    std::printf("CUDA     runtime %s (linked statically), driver %s\n",
                cudaVersion(cuda.runtimeVersion).c_str(), cudaVersion(cuda.driverVersion).c_str());
    if (cuda.devices.empty()) std::printf("         no device: %s\n", cuda.whyNone.c_str());
    for (const gpu::DeviceInfo& d : cuda.devices)
      std::printf("device %d %s, compute capability %d.%d, %d multiprocessors, %.1f GiB\n", d.index,
                  d.name.c_str(), d.computeMajor, d.computeMinor, d.multiprocessors,
                  static_cast<double>(d.memoryBytes) / (1024.0 * 1024.0 * 1024.0));
  }

  std::printf("\nBackends (--backend):\n");
  for (const BackendInfo& b : backends()) {
    std::string state;
    if (b.backend == Backend::Auto) {
      state = std::string("-> ") + backendName(resolveBackend(Backend::Auto));
    } else {
      const std::string why = unavailableReason(b.backend);
      state = why.empty() ? "available" : "unavailable";
    }
    std::printf("  %-14s %-12s %s\n", b.name, state.c_str(), b.description);
  }
  return 0;
}

}  // namespace rm::cli
