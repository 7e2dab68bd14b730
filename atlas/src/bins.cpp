// Age (months) x sex bins.
#include <cranio/atlas.h>
#include <cranio/core/error.h>
#include <cmath>
#include <sstream>

namespace cranio {
namespace {

std::string number(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

void check_edges(const AtlasOptions& o) {
  if (o.age_edges_months.size() < 2)
    throw InputError("age_edges_months needs at least two edges", {"", "", "[atlas] age_edges_months"});
  for (std::size_t i = 1; i < o.age_edges_months.size(); ++i)
    if (!(o.age_edges_months[i] > o.age_edges_months[i - 1]))
      throw InputError("age_edges_months must increase", {"", "", "[atlas] age_edges_months"});
}

std::string all_names(const AtlasOptions& o) {
  std::string s;
  for (const char* sex : {"F", "M"})
    for (std::size_t i = 0; i + 1 < o.age_edges_months.size(); ++i)
      s += (s.empty() ? "" : ", ") + BinKey{sex, o.age_edges_months[i], o.age_edges_months[i + 1]}.name();
  return s;
}

}  // namespace

std::string BinKey::name() const {
  return sex + "_" + number(age_lo) + "-" + number(age_hi) + "m";
}

BinKey bin_for(double age_months, const std::string& sex, const AtlasOptions& o) {
  check_edges(o);
  if (sex != "F" && sex != "M")
    throw InputError("sex '" + sex + "' is not F or M", {"", "", "sex"},
                     "pass --sex F or --sex M (the scan's PatientSex was missing or other)");
  if (!std::isfinite(age_months))
    throw InputError("the age is unknown", {"", "", "age"}, "pass --age-months N (no PatientAge or birth date)");
  const auto& e = o.age_edges_months;
  for (std::size_t i = 0; i + 1 < e.size(); ++i)
    if (age_months >= e[i] && age_months < e[i + 1]) return {sex, e[i], e[i + 1]};
  throw InputError("age " + number(age_months) + " months lies outside the bins (" + number(e.front()) + "-" +
                       number(e.back()) + " months)",
                   {"", "", "age"}, "change [atlas] age_edges_months to cover it");
}

BinKey parse_bin(const std::string& name, const AtlasOptions& o) {
  check_edges(o);
  for (const char* sex : {"F", "M"})
    for (std::size_t i = 0; i + 1 < o.age_edges_months.size(); ++i) {
      const BinKey k{sex, o.age_edges_months[i], o.age_edges_months[i + 1]};
      if (k.name() == name) return k;
    }
  throw InputError("unknown bin '" + name + "'", {"", "", "--bin"}, "bins are: " + all_names(o));
}

}  // namespace cranio
