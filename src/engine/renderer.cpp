#include "engine/renderer.h"

namespace rm {
namespace {

class FinishedRender final : public PendingRender {
 public:
  explicit FinishedRender(RenderStats stats) : stats_(std::move(stats)) {}
  RenderStats wait() override { return std::move(stats_); }

 private:
  RenderStats stats_;
};

}  // namespace

std::optional<std::string> Renderer::refuses(const RenderJob&, const FilmRegion&) const {
  return std::nullopt;
}

void checkJob(const Renderer& renderer, const RenderJob& job, const FilmRegion& film) {
  validateJob(job, film);
  if (std::optional<std::string> why = renderer.refuses(job, film))
    throw UnsupportedJob(std::string(renderer.name()) + ": " + *why);
}

std::unique_ptr<PendingRender> Renderer::submit(const RenderJob& job, FilmRegion& film,
                                                const RenderControl& control) {
  return std::make_unique<FinishedRender>(render(job, film, control));
}

}  // namespace rm
