#pragma once
/// Error tiers (STYLE §13): InputError at the input boundary (names file, key path, line),
/// InstabilityError when a run's state becomes unphysical, Error for everything else.
#include <stdexcept>
#include <string>

namespace fedem {

/// Base of every exception fedem throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a parameter out of range, a malformed file, an unknown key.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A run whose state went non-finite or unphysical; the message names the likely cause.
class InstabilityError : public Error {
 public:
  using Error::Error;
};

}  // namespace fedem

/// Always-on check of a cheap invariant; throws fedem::Error with the message.
#define FEDEM_VERIFY(cond, msg)                                   \
  do {                                                            \
    if (!(cond)) throw ::fedem::Error(std::string("fedem: ") + (msg)); \
  } while (false)
