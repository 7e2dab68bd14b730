// Howard Hinnant's days_from_civil / civil_from_days: eras of 400 years
// (146097 days), the year starting in March so that leap days fall last.
#include <cranio/core/civil_date.h>

#include <cstdio>

namespace cranio {

long days_from_civil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  return era * 146097 + yoe * 365 + yoe / 4 - yoe / 100 + doy - 719468;
}

std::string civil_from_days(long z) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  const long d = doy - (153 * mp + 2) / 5 + 1;
  const long m = mp < 10 ? mp + 3 : mp - 9;
  const long y = yoe + era * 400 + (m <= 2);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04ld%02ld%02ld", y, m, d);
  return buf;
}

std::optional<long> dicom_date_days(const std::string& d) {
  if (d.size() < 8) return std::nullopt;
  int y = 0, m = 0, dd = 0;
  if (std::sscanf(d.c_str(), "%4d%2d%2d", &y, &m, &dd) != 3 || m < 1 || m > 12 || dd < 1 || dd > 31)
    return std::nullopt;
  return days_from_civil(y, m, dd);
}

}  // namespace cranio
