// Predicted cluster scaling (docs/cluster.md): the simulator's network model
// (schedule::simulateCluster) on the task lists the renderer would make, for a 4K frame rendered
// image-parallel and a 1,000-frame 1080p sequence rendered frame-parallel, at 1 to 1024 nodes.
//
// Task costs are relative costs from the proposal's sampled estimate (counted DE evaluations, so
// deterministic), scaled so that a node renders the whole frame in --node-seconds (default: this
// machine's measured time for the frame, divided by --node-speedup, 16: a 32-core node). The
// networks are stated below with their sources; results are 64 bytes a pixel (today's task films)
// or 16 (what a rank sends for a PNG: each pixel collapsed to its mean colour and coverage, packed;
// at most 16 bytes at any sample count).
//
// Usage: raymarch_cluster_sim [SCENE.yaml] [--spp N] [--node-speedup K] [--node-seconds S]
//                             [--csv FILE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "engine/tasks.h"
#include "io/atomic_file.h"
#include "scene/overrides.h"
#include "scene/scene.h"
#include "schedule/decomposition.h"
#include "schedule/simulator.h"

namespace {

using namespace rm;
namespace sc = rm::schedule;

struct Network {
  const char* name;
  sc::NetworkModel model;
};

// HDR InfiniBand: 200 Gb/s (25 GB/s) links, about 1 us MPI latency (NVIDIA/Mellanox ConnectX-6
// figures); 10 GbE: 1.25 GB/s, about 25 us MPI latency over TCP.
const Network kNetworks[] = {{"HDR InfiniBand (25 GB/s; 1.5 us)", {1.5e-6, 25e9, 1e-6}},
                             {"10 GbE (1.25 GB/s; 25 us)", {25e-6, 1.25e9, 5e-6}}};

std::shared_ptr<CompiledScene> sized(const std::string& path, int w, int h, int spp) {
  Scene s = loadScene(path);
  SceneOverrides o;
  o.width = w;
  o.height = h;
  if (spp > 0) o.spp = spp;
  applyOverrides(s, o);
  return compileScene(s);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenePath = "bench/headline.yaml", csvPath;
  double speedup = 16.0, nodeSeconds = 0.0;
  int sppOverride = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "cluster_sim: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--node-speedup")
      speedup = std::atof(next());
    else if (a == "--node-seconds")
      nodeSeconds = std::atof(next());
    else if (a == "--csv")
      csvPath = next();
    else if (a == "--spp")
      sppOverride = std::atoi(next());
    else if (a[0] != '-')
      scenePath = a;
    else {
      std::fprintf(stderr, "cluster_sim: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const int W = 3840, H = 2160;
  const auto frame = sized(scenePath, W, H, sppOverride);
  const int spp = frame->settings.spp;
  // This machine's time for the 4K frame: a 960 x 540 render (all threads), times 16.
  if (nodeSeconds <= 0.0) {
    const auto small = sized(scenePath, W / 4, H / 4, sppOverride);
    const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 0);
    double best = 1e30;
    for (int k = 0; k < 3; ++k) {
      const RenderJob job = wholeImageJob(small);
      FilmRegion film = filmFor(job);
      const RenderStats s = cpu->render(job, film);
      best = std::min(best, s.seconds);
    }
    nodeSeconds = best * 16.0 / speedup;
    std::printf(
        "node: this machine renders the 4K frame in %.3f s (960x540 in %.4f s, x16); a "
        "node is %.0fx faster: %.4f s a frame\n",
        best * 16.0, best, speedup, nodeSeconds);
  } else {
    std::printf("node: %.4f s for the 4K frame (given)\n", nodeSeconds);
  }
  const sc::CostEstimator estimate = sampledCostEstimator(*frame, spp, 4, /*timed=*/false);

  std::string csv = "case,strategy,network,bytes_per_pixel,nodes,tasks,makespan,efficiency\n";
  const int nodeCounts[] = {1, 4, 16, 64, 256, 1024};
  struct Plan {
    const char* name;
    sc::DecomposeOptions d;
  };
  std::vector<Plan> plans(3);
  plans[0] = {"guided 128", {}};
  plans[0].d.strategy = sc::Strategy::Guided;
  plans[0].d.tileSize = 128;
  plans[1] = {"guided 64", {}};
  plans[1].d.strategy = sc::Strategy::Guided;
  plans[1].d.tileSize = 64;
  plans[2] = {"recursive T0/4096", {}};
  plans[2].d.strategy = sc::Strategy::Recursive;
  plans[2].d.thresholdDivisor = 4096;  // enough tasks for 1024 nodes (T0/64 gives ~100)
  std::printf("\n4K frame (%d x %d, %d spp), image-parallel; efficiency at N nodes:\n", W, H, spp);
  for (const Plan& p : plans) {
    const std::vector<sc::Task> tasks = sc::decompose(W, H, p.d, estimate);
    double total = 0.0;
    for (const sc::Task& t : tasks) total += t.estimate;
    std::vector<double> costs, bytes64, bytes16;
    for (const sc::Task& t : tasks) {
      costs.push_back(t.estimate / total * nodeSeconds);
      bytes64.push_back(88.0 + 64.0 * static_cast<double>(t.rect.area()));
      bytes16.push_back(88.0 + 16.0 * static_cast<double>(t.rect.area()));
    }
    for (const Network& net : kNetworks)
      for (int bpp : {64, 16}) {
        std::printf("  %-18s %zu tasks, %-34s %2d B/px:", p.name, tasks.size(), net.name, bpp);
        for (int n : nodeCounts) {
          const sc::SimulationResult r =
              sc::simulateCluster(costs, bpp == 64 ? bytes64 : bytes16, n, net.model, 3);
          std::printf(" %5d:%5.1f%%", n, 100.0 * r.efficiency);
          char line[256];
          std::snprintf(line, sizeof line, "4k-frame,%s,%s,%d,%d,%zu,%.6f,%.4f\n", p.name, net.name,
                        bpp, n, tasks.size(), r.makespan, r.efficiency);
          csv += line;
        }
        std::printf("\n");
      }
  }

  // A 1,000-frame 1080p sequence, frame-parallel: frame costs from the orbit example's frames
  // (counted estimates of its 96 frames, repeated), a 1080p frame a quarter of the 4K one; each
  // rank writes its frames (about 3 MB of PNG) to a parallel file system (assumed 20 GB/s in all,
  // 1 ms a file), which plays the part of rank 0's link.
  std::printf("\n1,000-frame 1080p sequence, frame-parallel (frames dealt to nodes whole):\n");
  std::vector<double> frameCosts, frameBytes;
  {
    const std::string orbit = "examples/mandelbulb_orbit.yaml";
    std::vector<double> rel;
    for (int f = 0; f < 96; f += 4) {
      Scene s = loadScene(orbit,
                          {{"object.mandelbulb.power", std::to_string(6.0 + 4.0 * f / 48.0), "sim"},
                           {"render.width", "96", "sim"},
                           {"render.height", "96", "sim"}});
      const auto c = compileScene(s);
      rel.push_back(sampledCostEstimator(*c, 1, 8, false)({0, 0, 96, 96}));
    }
    double mean = 0.0;
    for (double v : rel) mean += v / static_cast<double>(rel.size());
    for (int f = 0; f < 1000; ++f) {
      frameCosts.push_back(rel[static_cast<size_t>(f) % rel.size()] / mean * nodeSeconds / 4.0);
      frameBytes.push_back(3e6);
    }
  }
  sc::NetworkModel storage{1e-3, 20e9, 0.0};
  std::printf("  %-18s", "frame-parallel");
  for (int n : nodeCounts) {
    const sc::SimulationResult r = sc::simulateCluster(frameCosts, frameBytes, n, storage, 2);
    std::printf(" %5d:%5.1f%%", n, 100.0 * r.efficiency);
    char line[256];
    std::snprintf(line, sizeof line,
                  "1080p-sequence,frames,parallel file system 20 GB/s,0,%d,1000,%.6f,%.4f\n", n,
                  r.makespan, r.efficiency);
    csv += line;
  }
  std::printf("\n");
  if (!csvPath.empty()) io::writeTextFile(csvPath, csv);
  return 0;
}
