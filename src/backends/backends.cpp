#include "backends/backends.h"

#include <fstream>

#include "backends/cpu/cpu_renderer.h"
#include "backends/cuda/cuda_device.h"
#include "backends/gpu/host_runtime.h"
#include "backends/hybrid/hybrid_renderer.h"
#include "schedule/parallel_for.h"

namespace rm {

const std::vector<BackendInfo>& backends() {
  static const std::vector<BackendInfo> list = {
      {Backend::Auto, "auto", "cuda where a CUDA device is present, else cpu"},
      {Backend::Cpu, "cpu", "CPU threads, many pixels at a time with SIMD (the fastest)"},
      {Backend::CpuScalar, "cpu-scalar", "CPU threads, one pixel at a time (the reference)"},
      {Backend::Cuda, "cuda", "the GPU renderer on a CUDA device"},
      {Backend::CudaEmulated, "cuda-emulated",
       "for testing: the GPU renderer's code on the CPU, without a GPU (slow)"},
      {Backend::Hybrid, "hybrid", "CPU threads and the CUDA device on one task queue"},
  };
  return list;
}

std::optional<Backend> parseBackend(std::string_view name) {
  for (const BackendInfo& b : backends())
    if (name == b.name) return b.backend;
  return std::nullopt;
}

const char* backendName(Backend backend) {
  for (const BackendInfo& b : backends())
    if (b.backend == backend) return b.name;
  return "unknown";
}

std::string unavailableReason(Backend backend) {
  if (backend == Backend::Cuda || backend == Backend::Hybrid) {
    const gpu::CudaStatus& s = gpu::cudaStatus();
    if (s.devices.empty()) return s.whyNone;
  }
  return "";
}

CpuInfo cpuInfo() {
  CpuInfo c;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) c.model = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  c.threads = schedule::hardwareThreads();
  c.simd = cpuSimdName();
  c.packetLanes = cpuPacketLanes();
  return c;
}

Backend resolveBackend(Backend backend) {
  if (backend != Backend::Auto) return backend;
  return unavailableReason(Backend::Cuda).empty() ? Backend::Cuda : Backend::Cpu;
}

schedule::DecomposeOptions defaultDecomposition(Backend backend, const RendererOptions& options) {
  if (backend == Backend::Cuda || backend == Backend::CudaEmulated)
    return gpu::defaultDecomposition(options.gpu.schedule);
  schedule::DecomposeOptions d;
  if (backend == Backend::Hybrid) d.strategy = schedule::Strategy::Guided;
  return d;
}

bool rendersOnDevice(Backend backend) {
  return backend == Backend::Cuda || backend == Backend::CudaEmulated || backend == Backend::Hybrid;
}

RendererOptions defaultOptions(Backend backend) {
  RendererOptions o;
  if (backend == Backend::Hybrid) o.gpu.schedule = gpu::GpuSchedule::Persistent;
  return o;
}

std::unique_ptr<Renderer> makeRenderer(Backend backend, const RendererOptions& options) {
  backend = resolveBackend(backend);
  const std::string why = unavailableReason(backend);
  if (!why.empty())
    throw BackendUnavailable(std::string("the ") + backendName(backend) +
                             " backend cannot run here: " + why);
  auto cuda = [&] {
    try {
      return std::make_unique<gpu::GpuRenderer>(gpu::makeCudaRuntime(options.device), options.gpu,
                                                "cuda");
    } catch (const gpu::GpuError& e) {
      throw BackendUnavailable(std::string("the CUDA device cannot be used: ") + e.what());
    }
  };
  switch (backend) {
    case Backend::Auto:
    case Backend::Cpu:
      return std::make_unique<CpuRenderer>(CpuMode::Packet, options.threads);
    case Backend::CpuScalar:
      return std::make_unique<CpuRenderer>(CpuMode::Scalar, options.threads);
    case Backend::Cuda:
      return cuda();
    case Backend::CudaEmulated: {
      gpu::HostRuntimeOptions h;
      h.threads = options.threads;
      return std::make_unique<gpu::GpuRenderer>(gpu::makeHostRuntime(h), options.gpu,
                                                "cuda-emulated");
    }
    case Backend::Hybrid:
      return std::make_unique<HybridRenderer>(
          std::make_unique<CpuRenderer>(CpuMode::Packet, options.threads), cuda());
  }
  return nullptr;
}

std::unique_ptr<Renderer> makeRenderer(Backend backend, int threads) {
  RendererOptions o;
  o.threads = threads;
  return makeRenderer(backend, o);
}

}  // namespace rm
