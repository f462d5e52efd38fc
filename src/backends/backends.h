// The renderers the engine can be given, by name: the one place that knows every backend, so that
// drivers (the command line, benchmarks, tests) choose one without calling its code.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "backends/gpu/gpu_renderer.h"
#include "engine/renderer.h"

namespace rm {

enum class Backend {
  Auto,          // cuda where a CUDA device is present, else cpu
  Cpu,           // SIMD packets with lane refill (the default)
  CpuScalar,     // one pixel at a time: the reference path
  Cuda,          // the GPU renderer on a CUDA device
  CudaEmulated,  // the GPU renderer on the CPU emulation of a device (for testing it anywhere)
  Hybrid,        // CPU threads and the CUDA device on one task queue
};

struct BackendInfo {
  Backend backend;
  const char* name;  // as --backend takes it
  const char* description;
};

const std::vector<BackendInfo>& backends();
std::optional<Backend> parseBackend(std::string_view name);
const char* backendName(Backend backend);

// Why `backend` cannot render here (e.g. no CUDA device, and why), or "" when it can.
std::string unavailableReason(Backend backend);
// Auto resolved: Cuda where it is available, else Cpu; any other backend as it is.
Backend resolveBackend(Backend backend);

// A backend that cannot run here (no GPU, no driver, a build without CUDA).
class BackendUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RendererOptions {
  int threads = 0;      // CPU threads; 0 = all hardware threads
  gpu::GpuOptions gpu;  // the GPU renderer's launch strategy and streams
  int device = 0;       // the CUDA device
};

struct CpuInfo {
  std::string model;  // from /proc/cpuinfo, "" where unknown
  int threads = 1;    // hardware threads
  std::string simd;   // the packet renderer's SIMD target, e.g. "avx512bw"
  int packetLanes = 1;
};
CpuInfo cpuInfo();

// What a backend renders best with, unless the user says otherwise: its decomposition of the
// image (the GPU's by its launch strategy; the hybrid queue's, largest tasks first; the CPU's
// sampled-cost split), and whether it keeps a film on a device (a second, host copy of it).
schedule::DecomposeOptions defaultDecomposition(Backend backend, const RendererOptions& options);
bool rendersOnDevice(Backend backend);
// The options a backend starts from (the hybrid queue takes batches: resident warps suit them).
RendererOptions defaultOptions(Backend backend);

// Throws BackendUnavailable (with unavailableReason()) when the backend cannot run here.
std::unique_ptr<Renderer> makeRenderer(Backend backend, const RendererOptions& options);
std::unique_ptr<Renderer> makeRenderer(Backend backend, int threads = 0);

}  // namespace rm
