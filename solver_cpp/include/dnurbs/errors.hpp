// SPDX-License-Identifier: GPL-3.0-or-later
// Error types of the D-NURBS core. Bindings map InvalidArgument to Python's
// ValueError and NumericalError to RuntimeError; nothing here aborts.
#pragma once
#include <stdexcept>
#include <string>

namespace dnurbs {

// Bad input: the message names the argument and what is wrong with it.
struct InvalidArgument : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// A computation that could not proceed (non-finite state, singular system).
struct NumericalError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

inline void require(bool ok, const std::string& message) {
    if (!ok) throw InvalidArgument(message);
}

}  // namespace dnurbs
