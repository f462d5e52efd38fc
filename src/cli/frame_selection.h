// The frames `render --frames` renders: a frame spec ("0-99:5"), or with "chunk:K" one chunk of K
// frames, chosen by --chunk or by the task's index in a Slurm job array (SLURM_ARRAY_TASK_ID).
#pragma once

#include <string>
#include <vector>

namespace rm::cli {

// spec: --frames' value; chunk: --chunk's ("": not given); count: the animation's frames; output:
// -o's value (a chunk's frames need a file name pattern). Says which chunk it renders (unless
// quiet); an empty list is a chunk past the animation's end, nothing to render (also said).
// Throws UsageError naming the option or variable at fault.
std::vector<int> framesToRender(const std::string& spec, const std::string& chunk, int count,
                                const std::string& output, bool quiet);

}  // namespace rm::cli
