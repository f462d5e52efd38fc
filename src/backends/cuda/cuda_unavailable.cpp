// cuda_device.h in a build without CUDA (no nvcc when it was configured, or RAYMARCH_CUDA=OFF).
#include "backends/cuda/cuda_device.h"

namespace rm::gpu {

const CudaStatus& cudaStatus() {
  static const CudaStatus status = [] {
    CudaStatus s;
#if defined(RM_CUDA_NO_GPU)
    s.whyNone =
        "this raymarch was built without CUDA (there was no NVIDIA GPU when it was configured; "
        "-DRAYMARCH_CUDA=ON builds it wherever nvcc is found; see README, \"GPU rendering\")";
#elif defined(RM_CUDA_SWITCHED_OFF)
    s.whyNone =
        "this raymarch was built without CUDA (it was switched off when it was configured, "
        "RAYMARCH_CUDA=OFF; see README, \"GPU rendering\")";
#else
    s.whyNone =
        "this raymarch was built without CUDA (nvcc was not found when it was configured; see "
        "README, \"GPU rendering\")";
#endif
    return s;
  }();
  return status;
}

std::unique_ptr<DeviceRuntime> makeCudaRuntime(int) { throw GpuError(cudaStatus().whyNone); }

}  // namespace rm::gpu
