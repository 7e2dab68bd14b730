// The head frame from anatomical landmarks. Names are matched loosely
// (normalised_landmark_name), with the side written as a prefix or suffix:
// TRAGION_LEFT, tragion_l, Left Tragion, EuryonL, L_Po ...
#include <cranio/compare.h>
#include <cranio/core/closest_point.h>
#include <cranio/core/error.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

namespace cranio {
namespace {

enum class Side { None, Left, Right };

struct Kind {
  const char* label;               // for messages
  std::vector<std::string> bases;  // normalised spellings, full name first
};

const Kind kPorion{"porion", {"PORION", "PO"}};
const Kind kTragion{"tragion", {"TRAGION", "TR", "T"}};
const Kind kEuryon{"euryon", {"EURYON", "EU"}};
const Kind kOrbitale{"orbitale", {"ORBITALE", "OR"}};
const Kind kGlabella{"glabella", {"GLABELLA", "G"}};
const Kind kNasion{"nasion", {"NASION", "N"}};
const Kind kSellion{"sellion", {"SELLION", "SE"}};
const Kind kSubnasale{"subnasale", {"SUBNASALE", "SN"}};
const Kind kOpisthocranion{"opisthocranion", {"OPISTHOCRANION", "OP"}};
const Kind kOpisthion{"opisthion", {"OPISTHION"}};
const Kind kVertex{"vertex", {"VERTEX", "V"}};

struct Found {
  Eigen::Vector3d p;
  std::string name;
};

std::vector<std::string> spellings(const Kind& kind, Side side) {
  std::vector<std::string> out;
  for (const std::string& b : kind.bases) {
    if (side == Side::None) {
      out.push_back(b);
      continue;
    }
    const std::array<std::string, 2> marks =
        side == Side::Left ? std::array<std::string, 2>{"LEFT", "L"} : std::array<std::string, 2>{"RIGHT", "R"};
    for (const std::string& s : marks) {
      out.push_back(b + s);
      out.push_back(s + b);
    }
  }
  return out;
}

std::optional<Found> find(const LandmarkSet& set, const Kind& kind, Side side) {
  const std::vector<std::string> names = spellings(kind, side);
  std::optional<Found> hit;
  for (const Landmark& l : set.points) {
    const std::string n = normalised_landmark_name(l.name);
    if (std::find(names.begin(), names.end(), n) == names.end()) continue;
    if (hit)
      throw InputError("landmark " + std::string(kind.label) + " appears twice ('" + hit->name + "', '" + l.name + "')",
                       {{}, {}, "landmarks"}, "keep one point per landmark");
    hit = Found{l.position, l.name};
  }
  return hit;
}

// The first kind with both sides present.
std::optional<std::pair<Found, Found>> find_pair(const LandmarkSet& set, std::initializer_list<const Kind*> kinds,
                                                 const Kind*& which) {
  for (const Kind* k : kinds) {
    auto l = find(set, *k, Side::Left), r = find(set, *k, Side::Right);
    if (l && r) {
      which = k;
      return std::make_pair(*l, *r);
    }
  }
  return std::nullopt;
}

std::optional<Found> find_first(const LandmarkSet& set, std::initializer_list<const Kind*> kinds) {
  for (const Kind* k : kinds)
    if (auto f = find(set, *k, Side::None)) return f;
  return std::nullopt;
}

[[noreturn]] void missing(const std::string& what) {
  throw InputError("the landmarks lack " + what, {{}, {}, "landmarks"},
                   "a landmark frame needs left and right porion, tragion or euryon, and either orbitale (Frankfurt "
                   "horizontal) or glabella/nasion/sellion with opisthocranion/opisthion (docs/comparison.md)");
}

}  // namespace

LandmarkFrame landmark_head_frame(const LandmarkSet& set, const Mesh* surface, const LandmarkFrameOptions& o) {
  LandmarkFrame out;
  const Kind* lateral = nullptr;
  const auto pair = find_pair(set, {&kPorion, &kTragion, &kEuryon}, lateral);
  if (!pair) missing("a left and right ear or width pair (porion, tragion or euryon)");
  const auto& [left, right] = *pair;
  out.used = {left.name, right.name};
  Eigen::Vector3d x = left.p - right.p;
  const double width = x.norm();
  if (!(width >= o.min_lateral_width_mm))
    throw InputError("the left and right " + std::string(lateral->label) + " ('" + left.name + "', '" + right.name +
                         "') are only " + std::to_string(static_cast<int>(std::lround(width))) + " mm apart",
                     {{}, {}, "landmarks"},
                     "they give no left-right axis: check that they lie on the two sides of the head");
  x /= width;
  const Eigen::Vector3d mid = 0.5 * (left.p + right.p);

  // The anterior direction: to orbitale (Frankfurt), else along head length.
  Eigen::Vector3d anterior;
  const auto orb_l = find(set, kOrbitale, Side::Left), orb_r = find(set, kOrbitale, Side::Right);
  const auto orb_mid = find(set, kOrbitale, Side::None);
  const bool ear_pair = lateral != &kEuryon;
  if (ear_pair && (orb_l || orb_r || orb_mid)) {
    Eigen::Vector3d orb = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto* f : {&orb_l, &orb_r, &orb_mid})
      if (*f) {
        orb += (*f)->p;
        out.used.push_back((*f)->name);
        ++n;
      }
    anterior = orb / n - mid;
    out.definition = "frankfurt";
  } else {
    const auto front = find_first(set, {&kGlabella, &kNasion, &kSellion});
    const auto back = find_first(set, {&kOpisthocranion, &kOpisthion});
    if (!front || !back)
      missing(ear_pair ? "orbitale, and glabella/nasion/sellion with opisthocranion/opisthion"
                       : "glabella/nasion/sellion with opisthocranion/opisthion");
    anterior = front->p - back->p;
    out.used.push_back(front->name);
    out.used.push_back(back->name);
    out.definition = "head_length";
  }
  anterior -= anterior.dot(x) * x;
  if (!(anterior.norm() > 1e-3 * width))
    throw InputError("the anterior landmarks lie on the left-right axis", {{}, {}, "landmarks"});
  const Eigen::Vector3d p = -anterior.normalized();  // posterior
  const Eigen::Vector3d z = x.cross(p);              // superior: L x P = S in LPS

  // Origin: on the ear axis, moved sideways onto the mid-sagittal plane of
  // the midline landmarks (when the file has any).
  Eigen::Vector3d origin = mid;
  double lateral_offset = 0.0;
  int midline = 0;
  for (const Kind* k : {&kNasion, &kSellion, &kGlabella, &kSubnasale, &kOpisthocranion, &kOpisthion, &kVertex})
    if (auto f = find(set, *k, Side::None)) {
      lateral_offset += (f->p - mid).dot(x);
      ++midline;
    }
  if (midline > 0) origin += (lateral_offset / midline) * x;

  // Nasion and vertex lie above the Frankfurt plane on every head; below it,
  // the file is mirrored (left and right labels on a left-handed scan).
  for (const Kind* k : {&kNasion, &kGlabella, &kVertex})
    if (auto f = find(set, *k, Side::None); f && out.definition == "frankfurt" && (f->p - origin).dot(z) < 0.0)
      throw InputError(std::string(k->label) + " lies below the Frankfurt plane", {{}, {}, "landmarks"},
                       "the scan or its landmarks are mirrored: check the left and right labels, or mirror the "
                       "scan with `cranio mesh transform --frame` first");

  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = p.transpose();
  R.row(2) = z.transpose();
  out.to_lps.R = R;
  out.to_lps.t = -R * origin;

  out.surface_median_mm = std::numeric_limits<double>::quiet_NaN();
  if (surface != nullptr && surface->F.rows() > 0) {
    const ClosestPoint cp(*surface);
    std::vector<double> d;
    for (const std::string& name : out.used)
      for (const Landmark& l : set.points)
        if (l.name == name) d.push_back((cp(l.position) - l.position).norm());
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    out.surface_median_mm = d[d.size() / 2];
    if (out.surface_median_mm > o.max_surface_distance_mm)
      throw InputError("the frame's landmarks lie " + std::to_string(static_cast<int>(out.surface_median_mm)) +
                           " mm from the surface (median)",
                       {{}, {}, "landmarks"},
                       "the landmarks must be in the mesh file's coordinates (the same export, both LPS or both RAS)");
  }
  return out;
}

}  // namespace cranio
