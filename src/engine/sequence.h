// Rendering frames of a scene that changes with time, as the 2016 RAYMARCHING proposal's frame
// pipeline does: while frame n renders, frame n + 1's scene is compiled on another thread. A
// renderer that renders on its own (a GPU: Renderer::maxInFlight() of 2) is given frame n + 1
// before frame n is finished, so that frame n is copied back and delivered (onFrame) while frame
// n + 1 renders. The first frames are split by sampled cost estimates; every later one by the task
// costs measured on the latest finished frame, not by new samples (that split takes milliseconds:
// schedule::estimatorFromMeasured is indexed): the frame before it on the CPU, the one before that
// with two frames in flight. With reuseMeasuredCosts off, every frame is split by sampled
// estimates, in the background too.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/renderer.h"

namespace rm {

struct SequenceSpec {
  int first = 0, last = 0, step = 1;  // frames first, first + step, ... up to last
  std::vector<int> frames;            // or these, in this order, when not empty
  double fps = 24.0;                  // frame n is at time n / fps seconds
  // The scene at a frame's time, compiled (an animation evaluates its tracks here). Called for
  // each frame in order, one call at a time, possibly from another thread than the caller's.
  std::function<std::shared_ptr<const CompiledScene>(int frame, double time)> sceneAt;
  // Region, decomposition and samples of every frame; scene, tasks, frame and time are set per
  // frame.
  RenderJob base;
  bool pipelined = true;           // prepare frame n + 1 while frame n renders
  bool reuseMeasuredCosts = true;  // split by the previous frame's measured task costs
};

struct FrameStats {
  int frame = 0;
  double time = 0.0;
  RenderStats render;
  double prepareSeconds = 0.0;  // compiling and decomposing this frame
  double overlapSeconds = 0.0;  // of that, the time spent while the previous frame rendered
  double waitSeconds = 0.0;     // waiting for this frame's preparation (pipelined)
  // Whose costs split this frame: the frame whose measured task times were used (the latest
  // finished one), -1 for sampled estimates, -2 when the strategy uses no costs (uniform, dynamic).
  int costsFrom = -1;
  // Frames on the renderer, this one included, when it was submitted (2: rendered while the
  // previous one was being delivered).
  int inFlight = 1;
  // Seconds from the start of the sequence: given to the renderer, finished (its film
  // complete), delivered (onFrame returned).
  double submitted = 0.0, finished = 0.0, delivered = 0.0;
  // Of this frame's delivery (finishing its wait, assembly and onFrame), the time during which
  // the next frame was already rendering.
  double deliverOverlapSeconds = 0.0;
};

// Renders the frames in order; after each, calls onFrame(stats, film) on the calling thread.
// Returns every frame's statistics. Stops after the current frame when control.cancel is set;
// control.progress receives the fraction of the whole sequence.
std::vector<FrameStats> renderSequence(
    Renderer& renderer, const SequenceSpec& spec,
    const std::function<void(const FrameStats&, const FilmRegion&)>& onFrame,
    const RenderControl& control = {});

// The frame numbers of a spec, in order: `frames`, or first to last by step.
std::vector<int> sequenceFrames(const SequenceSpec& spec);

// Resuming a sequence: the frames of `frames` that are not finished (finished(frame) false: its
// output is not there yet), in order. A driver whose outputs are written atomically asks whether
// a frame's file exists, so a sequence stopped at any moment resumes where it stopped.
std::vector<int> framesLeft(const std::vector<int>& frames,
                            const std::function<bool(int frame)>& finished);

}  // namespace rm
