#include "cli/schedule_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "io/pixel_font.h"

namespace rm::cli {

void drawSplits(std::vector<float>& rgb, int width, int height,
                const std::vector<TaskRecord>& tasks) {
  auto put = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    float* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
    p[0] = 1.0f, p[1] = 0.85f, p[2] = 0.1f;
  };
  for (const TaskRecord& t : tasks) {
    const schedule::Rect& r = t.rect;
    for (int x = r.x0; x < r.x1; ++x) put(x, r.y0), put(x, r.y1 - 1);
    for (int y = r.y0; y < r.y1; ++y) put(r.x0, y), put(r.x1 - 1, y);
  }
}

std::string taskTimesCsv(const std::vector<TaskRecord>& tasks) {
  std::string out = "task,x0,y0,x1,y1,pixels,estimate,seconds,start,end,worker,evaluations\n";
  char line[256];
  for (size_t i = 0; i < tasks.size(); ++i) {
    const TaskRecord& t = tasks[i];
    std::snprintf(line, sizeof line, "%zu,%d,%d,%d,%d,%lld,%.9g,%.9f,%.9f,%.9f,%d,%llu\n", i,
                  t.rect.x0, t.rect.y0, t.rect.x1, t.rect.y1, static_cast<long long>(t.rect.area()),
                  t.estimate, t.end - t.start, t.start, t.end, t.worker,
                  static_cast<unsigned long long>(t.evaluations));
    out += line;
  }
  return out;
}

namespace {

// A step of 1, 2 or 5 times a power of ten that cuts [0, end] into about 5 to 10 pieces.
double tickStep(double end) {
  const double raw = end / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string tickLabel(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void fill(std::vector<float>& rgb, int width, int x0, int y0, int x1, int y1, float r, float g,
          float b) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      float* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = r, p[1] = g, p[2] = b;
    }
}

}  // namespace

std::vector<std::string> timelineRowNames(const RenderStats& stats, bool ranks) {
  std::vector<std::string> names;
  const bool cuda = stats.backend.rfind("cuda", 0) == 0;
  for (int w = 0; w < stats.threads; ++w) {
    if (ranks)
      names.push_back("rank " + std::to_string(w));
    else if (stats.backend == "hybrid" && w == stats.threads - 1)
      names.push_back("gpu");
    else if (cuda && stats.threads == 1)
      names.push_back("gpu");
    else if (cuda)
      names.push_back("stream " + std::to_string(w));
    else
      names.push_back("thread " + std::to_string(w));
  }
  return names;
}

std::vector<float> timelineImage(const std::vector<TaskRecord>& tasks,
                                 const std::vector<std::string>& rows, int width, int height) {
  std::vector<float> rgb(static_cast<size_t>(width) * height * 3, 0.12f);
  double end = 0.0;
  for (const TaskRecord& t : tasks) end = std::max(end, t.end);
  const int workers = static_cast<int>(rows.size());
  if (end <= 0.0 || workers < 1) return rgb;
  // The plot: a row per worker, named on the left; time in seconds along the bottom axis, its
  // caption and the legend under it.
  const float grey[3] = {0.75f, 0.75f, 0.75f};
  const int margin = 4, scale = 2, line = io::kGlyphHeight * scale;
  int left = 0;
  for (const std::string& name : rows) left = std::max(left, io::textWidth(name, scale));
  left += 3 * margin;
  const int bottom = 2 * line + 5 * margin;
  const int plotW = std::max(1, width - left - margin), plotH = std::max(1, height - bottom);
  const int rowHeight = std::max(1, (plotH - margin * (workers + 1)) / workers);
  auto xOf = [&](double t) { return left + static_cast<int>(t / end * (plotW - 1)); };
  for (size_t i = 0; i < tasks.size(); ++i) {
    const TaskRecord& t = tasks[i];
    const int x0 = xOf(t.start), x1 = std::max(x0 + 1, xOf(t.end));
    const int y0 = margin + t.worker * (rowHeight + margin);
    const int y1 = std::min(plotH, y0 + rowHeight);
    // Alternate two shades so that neighbouring tasks are told apart; the edge is darker.
    const float shade = (i % 2) ? 0.55f : 0.85f;
    fill(rgb, width, x0, y0, std::min(width, x1), y1, 0.2f * shade, 0.6f * shade, 0.95f * shade);
    fill(rgb, width, x0, y0, std::min(width, x0 + 1), y1, 0.05f, 0.05f, 0.05f);
  }
  for (int w = 0; w < workers; ++w) {
    const int y = margin + w * (rowHeight + margin) + (rowHeight - line) / 2;
    if (rowHeight >= line) io::drawText(rgb, width, height, margin, y, rows[w], scale, grey);
  }
  // The axis, a tick at every step and its time, the unit after the last.
  fill(rgb, width, left, plotH, left + plotW, plotH + 1, grey[0], grey[1], grey[2]);
  const double step = tickStep(end);
  for (int k = 0; k * step <= end * (1 + 1e-9); ++k) {
    const int x = xOf(k * step);
    fill(rgb, width, x, plotH, x + 1, std::min(height, plotH + margin), grey[0], grey[1], grey[2]);
    std::string label = tickLabel(k * step, step);
    if ((k + 1) * step > end * (1 + 1e-9)) label += " s";
    const int tx = std::min(width - io::textWidth(label, scale) - 1,
                            std::max(0, x - io::textWidth(tickLabel(k * step, step), scale) / 2));
    io::drawText(rgb, width, height, tx, plotH + 2 * margin, label, scale, grey);
  }
  const int captionY = plotH + 3 * margin + line;
  io::drawText(rgb, width, height, left, captionY, "time since the render began", scale, grey);
  const std::string legend = "a box per task, shades alternate";
  io::drawText(rgb, width, height, width - margin - io::textWidth(legend, scale), captionY, legend,
               scale, grey);
  return rgb;
}

}  // namespace rm::cli
