// Typed exceptions of hairfab (pmp's exceptions.h is the model).
//
// Library code never aborts on bad input: whatever comes from a file or a flag
// raises one of these, and the CLI turns it into one line on stderr and an
// exit code (2 for usage errors, 1 for failures).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace hairfab {

// Base of every hairfab exception.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// A user-supplied option or argument is out of range. Names the option.
class InvalidArgument : public Error {
 public:
  InvalidArgument(const std::string& option, const std::string& reason)
      : Error(option + ": " + reason), option_(option) {}
  // "chen.poisson.depth must be in [5, 12], got 14": the option's dotted
  // path followed by the reason as one sentence (declared fields, util/options.h).
  enum Sentence { kSentence };
  InvalidArgument(const std::string& option, const std::string& reason, Sentence)
      : Error(option + " " + reason), option_(option) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

// Reading or writing a file failed. The message names the file and, where
// known, the byte offset or the line, and says what was expected.
class IoError : public Error {
 public:
  struct Location {
    std::optional<std::uint64_t> byte_offset;  // for binary formats
    std::optional<std::uint64_t> line;         // 1-based, for text formats
  };
  IoError(const std::string& path, const std::string& reason, Location where = {});
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }
  const Location& where() const { return where_; }

 private:
  std::string path_;
  std::string reason_;
  Location where_;
};

// Input that is well formed but unusable for the algorithm (NaN points,
// empty strands, a non-manifold mesh where a manifold one is required).
class InvalidData : public Error {
 public:
  explicit InvalidData(const std::string& what) : Error(what) {}
};

// A violated internal invariant: a bug in hairfab, not in the input.
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& what) : Error(what) {}
};

}  // namespace hairfab
