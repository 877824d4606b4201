#pragma once
// Typed errors for bad input. Every one derives from InvalidInput (a std::invalid_argument), so a
// caller can catch the family or one kind; code() tells the kind without RTTI.
#include <stdexcept>
#include <string>

namespace bevplan {

/// What was wrong with the input.
enum class ErrorCode {
  InvalidMap,     ///< empty, null, badly strided or too large grid, or a bad resolution
  InvalidConfig,  ///< a configuration value that is NaN, infinite, negative or out of range
  OutOfBounds,    ///< start or goal outside the map
  Occupied,       ///< start or goal on an obstacle cell
  InvalidArray,   ///< an array of poses, points or samples of the wrong shape or length
};

class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(ErrorCode code, const std::string& what)
      : std::invalid_argument(what), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

class InvalidMap : public InvalidInput {
 public:
  explicit InvalidMap(const std::string& what) : InvalidInput(ErrorCode::InvalidMap, what) {}
};

class InvalidConfig : public InvalidInput {
 public:
  explicit InvalidConfig(const std::string& what) : InvalidInput(ErrorCode::InvalidConfig, what) {}
};

class OutOfBounds : public InvalidInput {
 public:
  explicit OutOfBounds(const std::string& what) : InvalidInput(ErrorCode::OutOfBounds, what) {}
};

class Occupied : public InvalidInput {
 public:
  explicit Occupied(const std::string& what) : InvalidInput(ErrorCode::Occupied, what) {}
};

class InvalidArray : public InvalidInput {
 public:
  explicit InvalidArray(const std::string& what) : InvalidInput(ErrorCode::InvalidArray, what) {}
};

/// Human-readable name of an error code ("InvalidMap", ...).
const char* to_string(ErrorCode code) noexcept;

/// A number for an error message: at most a dozen characters, whatever its size ("1e+300").
std::string shown(double value);

}  // namespace bevplan
