#pragma once
// The exit codes of every `hoverguard` subcommand, in one place (the README's exit-code table).
// Subcommands return these; an exception escaping a subcommand is mapped by ExitCodeFor in
// hoverguard_main.cc, and CLI11's own parse errors (105, 106, ...) are mapped to kBadInput there.

#include <exception>

namespace hoverguard::exit_codes {

inline constexpr int kOk = 0;               // done (a run that collided is still done)
inline constexpr int kInternalError = 1;    // an unexpected exception: a bug, please report it
inline constexpr int kBadInput = 2;         // command line, mission, world, profile, --out, journal
inline constexpr int kAssertionFailed = 3;  // --assert-no-collision: a run collided (or failed)
inline constexpr int kRunFailed = 4;        // `run`: diverged, bound_violated or exception
inline constexpr int kOutputFailed = 5;     // an output file could not be written (disk full, I/O)

// The code for an exception that escaped a subcommand: OutputError -> kOutputFailed;
// std::invalid_argument and std::runtime_error (FileLoadError, ...) -> kBadInput; anything else
// (std::logic_error, std::bad_alloc, ...) -> kInternalError.
int ExitCodeFor(const std::exception& e);

}  // namespace hoverguard::exit_codes
