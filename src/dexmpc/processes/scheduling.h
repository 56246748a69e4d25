/// \file
/// A loop process's place in the host's scheduler: the drivers, the world, the hub and the mocap
/// can run under SCHED_FIFO (real-time priority), as a robot's driver does, so that a planner
/// saturating the cores does not delay their 1 kHz ticks. It needs the privilege (root or
/// CAP_SYS_NICE, or an RLIMIT_RTPRIO): without it the process warns and runs as before.
#pragma once

namespace dexmpc {

/// priority 0: nothing changes. Returns whether the priority is in force; `name` heads the warning.
bool UseRealTimePriority(int priority, const char* name);

}  // namespace dexmpc
