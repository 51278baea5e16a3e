// The one place spsarl handles termination signals. SIGINT and SIGTERM set a flag that the run
// layer reads between iterations (a clean stop: status `interrupted`, a checkpoint, exit 130);
// nothing else happens inside the handler.
#pragma once

namespace spsarl::run {

/// Installs the SIGINT/SIGTERM handlers (idempotent). Commands call it once at start-up.
void install_stop_handlers() noexcept;

/// True once SIGINT or SIGTERM arrived (or request_stop() was called).
[[nodiscard]] bool stop_requested() noexcept;

/// Sets the flag as a signal would (tests, and a user's own main).
void request_stop() noexcept;

}  // namespace spsarl::run
