// X11 is confined to this file: its headers define macros (Success, None,
// Status) that clash with Eigen and VTK.
#include "x_display.h"

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace cranio::report_detail {

XDisplay::XDisplay(int attempts, int wait_ms) {
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0') {
    error_ = "no X display (Debian's VTK renders through X); run under xvfb-run for the pictures";
    return;
  }
  for (int a = 0; a < attempts; ++a) {
    display_ = XOpenDisplay(nullptr);
    if (display_ != nullptr) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms * (a + 1)));
  }
  error_ = std::string("cannot connect to the X display ") + name + " (" + std::to_string(attempts) +
           " attempts); check the X server, or run under xvfb-run";
}

XDisplay::~XDisplay() {
  if (display_ != nullptr) XCloseDisplay(static_cast<Display*>(display_));
}

}  // namespace cranio::report_detail
