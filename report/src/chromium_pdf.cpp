// report.pdf: the HTML report printed by headless Chromium, A4 from the
// page's print style.
#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>
#include <cranio/report.h>

#include "chromium.h"

namespace cranio {

namespace fs = std::filesystem;

void print_pdf(const fs::path& html, const fs::path& pdf, const ChromiumOptions& o) {
  const report_detail::TempDir tmp;
  const fs::path out = tmp.path() / "report.pdf";
  const report_detail::ChromiumRun run =
      report_detail::run_chromium(o, {"--no-pdf-header-footer", "--print-to-pdf=" + out.string()}, html,
                                  tmp.path() / "stdout.txt", tmp, "leave out --pdf");
  std::error_code ec;
  if (run.status == -1)
    throw EnvironmentError("Chromium did not finish the PDF within " + std::to_string(o.timeout_s) + " s", {},
                           "raise [report.chromium] timeout_s, or leave out --pdf");
  if (run.status != 0 || fs::file_size(out, ec) == 0 || ec)
    throw EnvironmentError(
        "Chromium could not print the PDF (exit " + std::to_string(run.status) + "): " + run.last_error, {},
        "check that '" + o.executable + "' runs headless, or leave out --pdf");
  write_atomically(pdf, [&](const fs::path& t) { fs::copy_file(out, t, fs::copy_options::overwrite_existing); });
}

}  // namespace cranio
