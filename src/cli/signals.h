// SIGINT and SIGTERM end a render promptly: the handlers only raise a flag, which the renderer
// (RenderControl::cancel) and the image writers check; the command then exits with 128 + the
// signal and writes nothing. A second signal ends the process at once.
#pragma once

#include <atomic>

namespace rm::cli {

void installSignalHandlers();
// Before the render begins (the scene read and compiled): SIGINT and SIGTERM say that nothing was
// written and end the process with 128 + the signal, as they would by default.
void installEarlySignalHandlers();
// Raised by SIGINT or SIGTERM.
const std::atomic<bool>& interruptFlag();
// The signal that raised it (0: none).
int interruptSignal();

}  // namespace rm::cli
