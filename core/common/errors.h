#pragma once
// Exceptions for bad input at a boundary (files, command line, links). Each message names the
// offending key, path or field so a user can fix it without reading the source.

#include <stdexcept>
#include <string>

namespace parallax {

/// Base of all user-facing input errors; the app prints what() and exits non-zero.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value is unknown, malformed or out of range.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

/// A file could not be read or has the wrong content.
class FileError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace parallax
