// Private: headless Chromium (Debian's `chromium`), which prints report.pdf
// and draws the still pictures with the report's own viewer. It runs with
// a fresh profile in a private temporary folder, without background
// networking, and is killed when it overruns the timeout. The pages are
// cranio's own, so the sandbox (unavailable to root and in most containers)
// is turned off. No X display is needed: WebGL draws through SwiftShader.
#pragma once

#include <cranio/report.h>

#include <filesystem>
#include <string>
#include <vector>

namespace cranio::report_detail {

// A private temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct ChromiumRun {
  int status = 0;          // exit status; -1: killed at the timeout
  std::string last_error;  // the log's last non-blank line, for the message
};

// Opens `page` (a local file) with `arguments` added to the headless ones;
// stdout goes to `stdout_file`. `work` holds the profile and the log.
// Throws EnvironmentError when Chromium cannot be started, with `without`
// (e.g. "leave out --pdf") in the hint; InputError for a timeout <= 0.
ChromiumRun run_chromium(const ChromiumOptions& options, const std::vector<std::string>& arguments,
                         const std::filesystem::path& page, const std::filesystem::path& stdout_file,
                         const TempDir& work, const std::string& without);

}  // namespace cranio::report_detail
