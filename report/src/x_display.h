// Private: the X display connection the renderings draw through (Debian's
// VTK renders only through X). VTK aborts the process when it cannot open
// the display itself; cranio opens it first, with retries, and hands it to
// VTK, so a display that is missing or refuses a connection only skips the
// pictures.
#pragma once

#include <string>

namespace cranio::report_detail {

class XDisplay {
 public:
  // Tries `attempts` times, waiting wait_ms, 2 wait_ms, ... in between
  // (an Xvfb under load refuses a connection now and then).
  XDisplay(int attempts, int wait_ms);
  ~XDisplay();
  XDisplay(const XDisplay&) = delete;
  XDisplay& operator=(const XDisplay&) = delete;
  [[nodiscard]] void* get() const { return display_; }  // an X11 Display*, or null
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  void* display_ = nullptr;
  std::string error_;
};

}  // namespace cranio::report_detail
