// Typed errors. Libraries throw these; only the CLI's error boundary turns
// them into exit codes and messages (docs/conventions.md lists the codes).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace cranio {

// Where a problem was found. Empty fields are omitted from the message.
struct ErrorContext {
  ErrorContext() = default;
  ErrorContext(std::string file_, std::string series_ = {}, std::string field_ = {}, std::string role_ = {})
      : file(std::move(file_)), series(std::move(series_)), field(std::move(field_)), role(std::move(role_)) {}
  std::string file;    // path of the offending input
  std::string series;  // DICOM SeriesInstanceUID, when one is involved
  std::string field;   // element, key or record, e.g. "face 12" or "[registration] mode"
  // Which input of a computation is to blame, when the library does not know
  // its file: "moving" / "fixed" (registration), "a" / "b" (comparison),
  // "member" (atlas). The caller that knows the files fills `file` from it
  // (with_file below); it is not part of the message.
  std::string role;
};

class Error : public std::runtime_error {
 public:
  Error(std::string problem, ErrorContext context = {}, std::string hint = {});
  [[nodiscard]] const std::string& problem() const { return problem_; }
  [[nodiscard]] const ErrorContext& context() const { return context_; }
  [[nodiscard]] const std::string& hint() const { return hint_; }

 private:
  std::string problem_;
  ErrorContext context_;
  std::string hint_;
};

// The user's input is wrong: unreadable or malformed files, bad values,
// bad configuration. The CLI exits with 3.
class InputError : public Error {
 public:
  using Error::Error;
};

// A configuration file or preset is wrong (unknown key, wrong type). Exit 3.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Valid input, but a computation could not produce a result. Exit 4.
class ComputationError : public Error {
 public:
  using Error::Error;
};

// The machine, not the input: a tool cranio runs is missing or failed, a
// disk is full, a folder cannot be written. Exit 6.
class EnvironmentError : public Error {
 public:
  using Error::Error;
};

// Whether a failed file operation's errno is the machine's fault (a full
// disk, a denied permission, a read-only or failing file system: exit 6)
// rather than a wrong path (missing folder, a file where a folder should be:
// exit 3).
bool environment_errno(int error_number);

// Throws the error for a failed write, rename or folder creation of `path`:
// EnvironmentError when environment_errno, else InputError; the message
// names the cause ("no space left on device") and the fix.
[[noreturn]] void throw_io_failure(const std::string& what, const std::string& path, int error_number);

// The same error of the same type with `file` set, e.g. once the caller has
// mapped the error's role onto the file it read for that role.
InputError with_file(const InputError& e, const std::string& file);

// One line: "file: series S: field: problem. Hint: hint"
std::string format_message(const ErrorContext& context, const std::string& problem, const std::string& hint);

}  // namespace cranio
