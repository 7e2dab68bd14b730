// Calendar arithmetic for ages: days between DICOM dates (YYYYMMDD, the
// proleptic Gregorian calendar) and months of a mean length.
#pragma once

#include <optional>
#include <string>

namespace cranio {

// The mean month of the Julian year, days (365.25 / 12), as the WHO growth
// standards count ages: ages in months from days.
inline constexpr double kDaysPerMonth = 30.4375;

// Days since 1970-01-01 of year y, month m (1-12), day d (1-31).
long days_from_civil(int y, int m, int d);
// YYYYMMDD of a day counted since 1970-01-01.
std::string civil_from_days(long days);
// Days since 1970-01-01 of a DICOM date (YYYYMMDD, anything after the
// eighth character ignored); nullopt when it is not one.
std::optional<long> dicom_date_days(const std::string& yyyymmdd);

}  // namespace cranio
