// `raymarch bench scaling`: strong scaling (a fixed image, 1..N threads) and weak scaling (K
// pixels per thread) for each decomposition strategy, as in section 3 of the 2016 RAYMARCHING
// proposal:
//   speed-up          S(n) = t1 / tn                  (weak: the scaled speed-up n t1 / tn)
//   strong efficiency e_n = 100 x1 t1 / (xn tn)       (x = threads, t = seconds)
//   weak efficiency   e_n = 100 t1 / tn
//   Karp-Flatt        e   = (1/S - 1/n) / (1 - 1/n)   (undefined at n = 1)
//   Amdahl bound      S(n) = 1 / ((1 - P) + P / n), with 1 - P the Karp-Flatt serial fraction
//                     measured at the largest thread count (strong scaling only).
// A point's time is the median of R renders after a warm-up render; a render's time is its
// decomposition (cost estimation and splitting) plus the rendering proper.
#include "cli/scaling.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "backends/backends.h"
#include "engine/job.h"
#include "io/atomic_file.h"
#include "scene/overrides.h"
#include "scene/scene.h"

namespace rm::cli {
namespace {

struct ScalingArgs {
  std::string scene;
  int threadsMax = 0;  // 0 = all cores
  std::vector<std::string> strategies;
  int repeat = 3;
  int width = 1024, height = 1024;
  int pixelsPerThread = 16;
  std::optional<int> spp;
  std::string study = "both";  // strong, weak or both
  std::string backend = "cpu";
  std::string csv;
  bool quiet = false;
};

struct Point {
  const char* study;  // "strong" or "weak"
  std::string strategy;
  int threads, width, height;
  double seconds;
  double speedup = 0, efficiency = 0;
  std::optional<double> karpFlatt, amdahl;
};

Point point(const char* study, const std::string& strategy, int threads, int w, int h, double t) {
  Point p;
  p.study = study;
  p.strategy = strategy;
  p.threads = threads;
  p.width = w;
  p.height = h;
  p.seconds = t;
  return p;
}

// 1..N when N <= 8, else the powers of two below N and N.
std::vector<int> threadCounts(int n) {
  std::vector<int> out;
  if (n <= 8) {
    for (int i = 1; i <= n; ++i) out.push_back(i);
  } else {
    for (int i = 1; i < n; i *= 2) out.push_back(i);
    out.push_back(n);
  }
  return out;
}

// width x height = pixels with width the largest divisor not above the square root.
std::pair<int, int> nearSquare(long long pixels) {
  long long w = static_cast<long long>(std::sqrt(static_cast<double>(pixels)));
  while (w > 1 && pixels % w) --w;
  if (w < 1) w = 1;
  return {static_cast<int>(w), static_cast<int>(pixels / w)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::optional<double> karpFlatt(double speedup, int n) {
  if (n <= 1 || speedup <= 0) return std::nullopt;
  return (1.0 / speedup - 1.0 / n) / (1.0 - 1.0 / n);
}

double amdahl(double serial, int n) { return 1.0 / (serial + (1.0 - serial) / n); }

class Bench {
 public:
  explicit Bench(const ScalingArgs& a)
      : args_(a),
        scene_(a.scene.empty() ? defaultScene() : loadScene(a.scene)),
        backend_(*parseBackend(a.backend)) {}

  // Median seconds of args_.repeat renders of width x height after one warm-up render.
  double time(schedule::Strategy strategy, int threads, int width, int height) {
    Scene scene = scene_;
    SceneOverrides o;
    o.width = width;
    o.height = height;
    o.spp = args_.spp;
    applyOverrides(scene, o);
    schedule::DecomposeOptions d;
    d.strategy = strategy;
    const RenderJob job = wholeImageJob(compileScene(scene), d);
    const std::unique_ptr<Renderer> renderer = makeRenderer(backend_, threads);
    // Each run's time as it ends (a warm-up, then the timed runs), so that a long study shows
    // progress; the median last.
    if (!args_.quiet) {
      std::fprintf(stderr, "  %-9s %3d threads %5d x %-5d runs:", schedule::strategyName(strategy),
                   threads, width, height);
      std::fflush(stderr);
    }
    std::vector<double> t;
    for (int i = 0; i <= args_.repeat; ++i) {
      FilmRegion film = filmFor(job);
      const RenderStats s = renderer->render(job, film);
      const double seconds = s.seconds + s.decomposeSeconds;
      if (i > 0) t.push_back(seconds);
      if (!args_.quiet) {
        std::fprintf(stderr, i == 0 ? " (warm-up %.3g s)" : " %.3g", seconds);
        std::fflush(stderr);
      }
    }
    const double m = median(t);
    if (!args_.quiet) std::fprintf(stderr, "; median %.4f s\n", m);
    return m;
  }

 private:
  const ScalingArgs& args_;
  Scene scene_;
  Backend backend_;
};

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string fmt(const std::optional<double>& v, const char* f = "%.6g") {
  return v ? fmt(*v, f) : std::string();
}

void printTable(const std::vector<Point>& pts, const char* study) {
  std::printf("\n%s scaling\n", study);
  std::printf("%-9s %7s %11s %10s %8s %10s %10s %8s\n", "strategy", "threads", "image", "seconds",
              "speedup", "effic. %", "Karp-Flatt", "Amdahl");
  for (const Point& p : pts) {
    if (std::string(p.study) != study) continue;
    const std::string image = std::to_string(p.width) + "x" + std::to_string(p.height);
    std::printf("%-9s %7d %11s %10.6f %8.3f %10.1f %10s %8s\n", p.strategy.c_str(), p.threads,
                image.c_str(), p.seconds, p.speedup, p.efficiency,
                p.karpFlatt ? fmt(*p.karpFlatt, "%.4f").c_str() : "-",
                p.amdahl ? fmt(*p.amdahl, "%.3f").c_str() : "-");
  }
}

std::string toCsv(const std::vector<Point>& pts) {
  std::string out =
      "study,strategy,threads,width,height,seconds,speedup,efficiency_percent,"
      "karp_flatt_serial_fraction,amdahl_bound\n";
  for (const Point& p : pts)
    out += std::string(p.study) + "," + p.strategy + "," + std::to_string(p.threads) + "," +
           std::to_string(p.width) + "," + std::to_string(p.height) + "," + fmt(p.seconds, "%.6f") +
           "," + fmt(p.speedup, "%.5f") + "," + fmt(p.efficiency, "%.3f") + "," +
           fmt(p.karpFlatt, "%.6f") + "," + fmt(p.amdahl, "%.5f") + "\n";
  return out;
}

// A strategy's strong scaling (a.width x a.height on 1..N threads) into `pts`; returns the
// serial fraction at the largest thread count, clamped to [0, 1].
std::optional<double> strongScaling(const ScalingArgs& a, Bench& bench, schedule::Strategy st,
                                    const std::vector<int>& counts, std::vector<Point>& pts) {
  const std::string name = schedule::strategyName(st);
  if (!a.quiet)
    std::fprintf(stderr, "%s: strong scaling, %d x %d\n", name.c_str(), a.width, a.height);
  const size_t first = pts.size();
  for (int n : counts)
    pts.push_back(
        point("strong", name, n, a.width, a.height, bench.time(st, n, a.width, a.height)));
  const double t1 = pts[first].seconds;
  for (size_t i = first; i < pts.size(); ++i) {
    Point& p = pts[i];
    p.speedup = t1 / p.seconds;
    p.efficiency = 100.0 * counts.front() * t1 / (p.threads * p.seconds);
    p.karpFlatt = karpFlatt(p.speedup, p.threads);
  }
  // The serial fraction at the largest thread count, clamped to [0, 1], bounds the curve.
  std::optional<double> serial = pts.back().karpFlatt;
  if (serial) serial = std::clamp(*serial, 0.0, 1.0);
  for (size_t i = first; i < pts.size(); ++i)
    if (serial) pts[i].amdahl = amdahl(*serial, pts[i].threads);
  return serial;
}

// A strategy's weak scaling (a.pixelsPerThread pixels a thread) into `pts`.
void weakScaling(const ScalingArgs& a, Bench& bench, schedule::Strategy st,
                 const std::vector<int>& counts, std::vector<Point>& pts) {
  const std::string name = schedule::strategyName(st);
  if (!a.quiet)
    std::fprintf(stderr, "%s: weak scaling, %d pixels per thread\n", name.c_str(),
                 a.pixelsPerThread);
  const size_t first = pts.size();
  for (int n : counts) {
    const auto [w, h] = nearSquare(static_cast<long long>(a.pixelsPerThread) * n);
    pts.push_back(point("weak", name, n, w, h, bench.time(st, n, w, h)));
  }
  const double t1 = pts[first].seconds;
  for (size_t i = first; i < pts.size(); ++i) {
    Point& p = pts[i];
    p.efficiency = 100.0 * t1 / p.seconds;
    p.speedup = p.threads * t1 / p.seconds;  // scaled (Gustafson) speed-up
    p.karpFlatt = karpFlatt(p.speedup, p.threads);
  }
}

struct Summary {
  std::string strategy;
  std::optional<double> serial;
};

// The tables, each strategy's serial fraction, and the CSV.
void report(const ScalingArgs& a, int nmax, const std::vector<Point>& pts,
            const std::vector<Summary>& summaries) {
  if (a.study != "weak") printTable(pts, "strong");
  if (a.study != "strong") printTable(pts, "weak");
  if (!summaries.empty())
    std::printf("\nserial fraction (Karp-Flatt at %d threads, strong scaling %d x %d)\n", nmax,
                a.width, a.height);
  for (const Summary& s : summaries) {
    if (!s.serial) {
      std::printf("%-9s undefined (one thread only)\n", s.strategy.c_str());
    } else if (*s.serial <= 0) {
      std::printf("%-9s %.4f  implied maximum speed-up: unbounded\n", s.strategy.c_str(),
                  *s.serial);
    } else {
      std::printf("%-9s %.4f  implied maximum speed-up 1/(1-P) = %.1f\n", s.strategy.c_str(),
                  *s.serial, 1.0 / *s.serial);
    }
  }
  if (!a.csv.empty()) {
    io::writeTextFile(a.csv, toCsv(pts));
    if (!a.quiet) std::fprintf(stderr, "wrote %s\n", a.csv.c_str());
  }
}

int runStudy(const ScalingArgs& a) {
  if (!a.csv.empty()) io::checkWritable(a.csv);  // before a study of minutes
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int nmax = a.threadsMax > 0 ? a.threadsMax : hw;
  std::vector<schedule::Strategy> strategies;
  if (a.strategies.empty()) {
    strategies = schedule::allStrategies();
  } else {
    for (const std::string& s : a.strategies) strategies.push_back(*schedule::parseStrategy(s));
  }
  const std::vector<int> counts = threadCounts(nmax);
  Bench bench(a);
  std::vector<Point> pts;
  std::vector<Summary> summaries;
  for (schedule::Strategy st : strategies) {
    if (a.study != "weak")
      summaries.push_back({schedule::strategyName(st), strongScaling(a, bench, st, counts, pts)});
    if (a.study != "strong") weakScaling(a, bench, st, counts, pts);
  }
  report(a, nmax, pts, summaries);
  return 0;
}

}  // namespace

struct ScalingCommand::Args : ScalingArgs {};

ScalingCommand::ScalingCommand() : args_(std::make_unique<Args>()) {}
ScalingCommand::~ScalingCommand() = default;

int ScalingCommand::run() { return runStudy(*args_); }

CLI::App* ScalingCommand::add(CLI::App& bench) {
  Args* args = args_.get();
  CLI::App* cmd = bench.add_subcommand(
      "scaling",
      "Strong and weak scaling of every decomposition strategy: times, speed-up, efficiency, "
      "Karp-Flatt serial fraction and the Amdahl bound (table, and CSV for bench/plot-scaling.py)");
  cmd->add_option("scene", args->scene, "Scene file (YAML); omitted: the built-in Mandelbulb")
      ->type_name("FILE")
      ->check(CLI::ExistingFile.description(""));
  cmd->add_option("--threads-max", args->threadsMax,
                  "Largest thread count, 1 to 1024 (default: all cores); counts 1..N, or powers of "
                  "two and N when N > 8")
      ->type_name("N")
      ->check(CLI::Range(1, 1024).description(""));
  cmd->add_option("--strategies", args->strategies,
                  "Comma-separated decomposition strategies, from uniform, recursive, dynamic, "
                  "guided (default: all four)")
      ->type_name("LIST")
      ->delimiter(',')
      ->check(CLI::IsMember({"uniform", "recursive", "dynamic", "guided"}).description(""));
  cmd->add_option("--repeat", args->repeat,
                  "Renders per point, after a warm-up, 1 to 1000; the median is kept")
      ->type_name("N")
      ->check(CLI::Range(1, 1000).description(""))
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Strong scaling: image width in pixels")
      ->type_name("N")
      ->check(CLI::Range(1, 32768).description(""))
      ->capture_default_str();
  cmd->add_option("--height", args->height, "Strong scaling: image height in pixels")
      ->type_name("N")
      ->check(CLI::Range(1, 32768).description(""))
      ->capture_default_str();
  cmd->add_option("--pixels-per-thread", args->pixelsPerThread, "Weak scaling: pixels per thread")
      ->type_name("N")
      ->check(CLI::Range(1, 1 << 24).description(""))
      ->capture_default_str();
  cmd->add_option("--spp", args->spp, "Samples per pixel, 1 to 65536 (default: the scene's)")
      ->type_name("N")
      ->check(CLI::Range(1, 65536).description(""));
  cmd->add_option("--study", args->study, "Which study: strong, weak or both")
      ->type_name("WORD")
      ->check(CLI::IsMember({"strong", "weak", "both"}).description(""))
      ->capture_default_str();
  cmd->add_option("--csv", args->csv, "Write the points as CSV (for bench/plot-scaling.py)")
      ->type_name("PATH");
  // Thread scaling: the CPU renderers.
  const std::vector<std::string> backendNames = {backendName(Backend::Cpu),
                                                 backendName(Backend::CpuScalar)};
  cmd->add_option("--backend", args->backend, "CPU renderer: cpu or cpu-scalar")
      ->type_name("NAME")
      ->check(CLI::IsMember(backendNames).description(""))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress messages (the tables are still printed)");
  return cmd;
}

}  // namespace rm::cli
