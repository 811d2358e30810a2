// SPDX-License-Identifier: Apache-2.0
// A command that may run estimators driftlab did not write, run in a child
// process that its parent watches, so that no fault of theirs passes for a
// result. A plugin is code in driftlab's own process: it can call exit(0) or
// _exit(0), crash, or never return, and the process can then neither say so
// nor stop it. The parent can: it reads which estimator call was in flight
// (EstimatorCallWatch, in memory the two share), kills the child when a call
// runs past its limit, and when the child ends by any path but its own
// (an exit before the command finished, a signal) it says what ended it,
// naming the estimator and the call, and exits 1.
//
// The child is its descendants' subreaper and kills what they leave behind
// (a program's setsid child) before it exits. It dies with its parent
// (PR_SET_PDEATHSIG); SIGINT, SIGTERM and SIGHUP sent to the parent are
// passed on to it. DRIFTLAB_UNWATCHED=1 in the environment runs the command
// in one process instead, for a debugger; its faults are then not caught.
#pragma once

#include <functional>
#include <string>

namespace driftlab {

// Runs `command` in the watched child, which exits with the command's code.
// The parent exits with the code to end with: the command's own when it
// finished; else 1, with `on_fault` given the one line that says why. Returns
// (the command's code) only where no child could be had and the command ran
// unwatched, or with DRIFTLAB_UNWATCHED=1.
int run_supervised(const std::function<int()>& command, const std::function<void(const std::string&)>& on_fault);

}  // namespace driftlab
