// The one place spsarl handles termination signals: SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1,
// SIGUSR2, SIGXCPU and SIGALRM (what terminals, supervisors, cron, `timeout` and batch schedulers
// send), and SIGPIPE (`| head`). Before a run has touched any file, a signal ends the process at
// once (exit 130): nothing is half-written, and a slow set-up stays interruptible; SIGPIPE is
// ignored then instead, so a write to a closed pipe fails with EPIPE and the command reports the
// undelivered output (exit 1): a broken pipe is not an interrupt. Once files are being written, a
// signal (SIGPIPE included) only sets a flag that the run layer reads between iterations: a clean
// stop with status `interrupted`, a checkpoint, and exit 130.
#pragma once

namespace spsarl::run {

/// Installs the handlers (idempotent), in the exit-at-once mode. Commands call it at start-up.
void install_stop_handlers() noexcept;

/// From now on a signal only requests a clean stop (call before modifying any file).
void defer_stop_signals() noexcept;

/// True once a termination signal arrived in the deferred mode (or request_stop() was called).
[[nodiscard]] bool stop_requested() noexcept;

/// The number of the last stop signal, or 0 (request_stop()).
[[nodiscard]] int stop_signal() noexcept;

/// Sets the flag as a signal would (tests, and a user's own main).
void request_stop() noexcept;

}  // namespace spsarl::run
