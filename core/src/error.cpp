#include <cranio/core/assert.h>
#include <cranio/core/error.h>
#include <cranio/core/privacy.h>

#include <cerrno>
#include <system_error>

#include <cstdio>
#include <cstdlib>

namespace cranio {

std::string format_message(const ErrorContext& context, const std::string& problem, const std::string& hint) {
  std::string out;
  if (!context.file.empty()) out += context.file + ": ";
  // The series by its key, never its UID (docs/conventions.md, "Privacy").
  if (!context.series.empty()) out += "series " + series_key(context.series) + ": ";
  if (!context.field.empty()) out += context.field + ": ";
  out += problem;
  if (!hint.empty()) out += ". Hint: " + hint;
  return out;
}

Error::Error(std::string problem, ErrorContext context, std::string hint)
    : std::runtime_error(format_message(context, problem, hint)),
      problem_(std::move(problem)),
      context_(std::move(context)),
      hint_(std::move(hint)) {}

InputError with_file(const InputError& e, const std::string& file) {
  ErrorContext c = e.context();
  c.file = file;
  return InputError(e.problem(), c, e.hint());
}

namespace detail {
// A broken invariant is a programming error: report where and stop, so that
// tests fail loudly instead of continuing with corrupt state.
void assertion_failed(const char* expr, const char* file, int line, const char* message) {
  std::fprintf(stderr, "cranio: internal invariant broken at %s:%d: %s (%s)\n", file, line, message, expr);
  std::abort();
}
}  // namespace detail

bool environment_errno(int e) {
  switch (e) {
    case ENOENT:
    case ENOTDIR:
    case EISDIR:
    case ENAMETOOLONG:
    case EINVAL:
    case EEXIST:
      return false;
    default:
      return true;
  }
}

void throw_io_failure(const std::string& what, const std::string& path, int e) {
  const std::string cause = e != 0 ? std::generic_category().message(e) : "unknown cause";
  std::string hint = "check the path";
  if (e == ENOSPC || e == EDQUOT) hint = "free disk space, or write the output elsewhere";
  if (e == EACCES || e == EPERM) hint = "write where you have permission, or ask for it";
  if (e == EROFS) hint = "the file system is read-only: write the output elsewhere";
  if (environment_errno(e)) throw EnvironmentError(what + ": " + cause, ErrorContext(path), hint);
  throw InputError(what + ": " + cause, ErrorContext(path), hint);
}

}  // namespace cranio
