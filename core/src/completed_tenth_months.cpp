// Age privacy (see privacy.h): completed tenths of a month, as ages are
// counted in completed units.
#include <cranio/core/privacy.h>

#include <cmath>

namespace cranio {

double completed_tenth_months(double age_months) {
  if (!std::isfinite(age_months)) return age_months;
  // The 1e-9 keeps an exact tenth (3.0 from "003M") from flooring to 2.9
  // through rounding in the product.
  return std::floor(age_months * 10.0 + 1e-9) / 10.0;
}

}  // namespace cranio
