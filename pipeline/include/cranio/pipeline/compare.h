// Comparison (`cranio compare`): thesis chapter 3 plus its outputs.
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/input_frame.h>
#include <cranio/pipeline/results_dicom.h>

#include <algorithm>
#include <cmath>

namespace cranio {

// ---------------------------------------------------------------------------
// Comparison (`cranio compare`): thesis chapter 3 plus its outputs.

struct CompareRequest {
  std::string a;            // pre-surgery or subject surface
  std::string b;            // post-surgery or reference surface; empty with an atlas
  std::string atlas_store;  // compare against this store's bin mean instead of b
  std::string bin;          // the bin; empty: from age and sex
  double age_months = std::numeric_limits<double>::quiet_NaN();
  std::string sex;
  FrameRequest frame;                     // the inputs' frame (both; a CT stays in its headers' LPS)
  bool accept_poor_registration = false;  // go on when b did not land on a ([compare.quality]); the report says so
  std::filesystem::path out_dir;
  bool pdf = false;               // also report.pdf, printed by headless Chromium ([report.chromium])
  bool keep_identifiers = false;  // the input file names in the report (default: "scan a", "scan b")
  // --dicom-out: the report (printed, as with --pdf) and the findings as
  // DICOM objects in the patient's study; --store-to-pacs sends them.
  ResultsDicomRequest dicom;
};

// Scan a's measures on the standards clinics read them against
// (docs/indices.md): CVAI and its CHOA level, CVA, the cephalic index's
// class, head circumference on the WHO standard. NaN / 0 / empty where the
// surface gives no such index.
struct StandardMeasures {
  double cvai_percent = std::numeric_limits<double>::quiet_NaN();
  int choa_level = 0;                                        // 1-5; 0: no CVAI
  double cva_mm = std::numeric_limits<double>::quiet_NaN();  // |diagonal difference|
  double cephalic_index = std::numeric_limits<double>::quiet_NaN();
  std::string cephalic_index_class;
  StandardPlacement head_circumference_who;  // cm
};
StandardMeasures standard_measures(const HeadIndices& indices, double age_months, const std::string& sex);
nlohmann::json standard_measures_json(const StandardMeasures& measures);
// One line: "CVAI 7.4 % (CHOA level 3: ...), CVA 9.1 mm; CI 84.0 (...); HC ...".
std::string standard_measures_text(const StandardMeasures& measures);

// A measure of scan a placed among an atlas bin's members' (docs/indices.md,
// "Among the atlas bin"): NaN / 0 where too few members give it.
struct BinPlacement {
  std::string bin;
  int members = 0;      // members that give the measure
  int min_members = 3;  // fewer: no range ([atlas.member_measures])
  // Scan a's value measured as the members are: without its face when the
  // store cuts faces (it may then differ from the finding's value).
  double value = std::numeric_limits<double>::quiet_NaN();
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();  // sample SD of the members
  double z = std::numeric_limits<double>::quiet_NaN();   // (value - mean) / sd
  // Mid-rank percentile among the members: 100 (below + equal / 2) / members.
  double percentile = std::numeric_limits<double>::quiet_NaN();
  int below = 0;  // members below the value
  [[nodiscard]] bool placed() const { return members >= std::max(min_members, 2) && std::isfinite(z); }
};
void to_json(nlohmann::json& j, const BinPlacement& p);

// A bin's members' measures, by the settings of this run.
struct BinMemberMeasures {
  std::string bin;
  std::vector<MemberMeasures> members;  // every member's, in merge order
  int measured_now = 0;                 // members measured by this call (none kept, or kept by other settings)
  bool recorded = true;                 // false: the store could not be written; measured for this run only
  std::string not_recorded;             // why
};
// The measures the store keeps per member and places scan a's among:
// cvai_percent, cva_mm, cephalic_index, head_circumference_cm, volume_ml,
// PAS, AS (NaN ones absent).
std::map<std::string, double> head_measure_values(const HeadMeasures& measures);
// The settings' digest that names how members are measured ([compare] but
// its registration, refinement and quality gate).
std::string member_measure_method(const Settings& settings);
// The bin's members' measures: read from the store, and measured from their
// stored surfaces (as measure_head does) where the store has none by these
// settings, or for every member with `remeasure`; then recorded. A store
// that cannot be written keeps them for this run only (`recorded` false).
BinMemberMeasures bin_member_measures(const std::string& store, const std::string& bin, const Run& run,
                                      bool remeasure = false);
// Each of scan a's measures among the members'.
std::map<std::string, BinPlacement> place_among_members(const std::map<std::string, double>& values,
                                                        const BinMemberMeasures& bin,
                                                        const MemberMeasureOptions& options);

// One line of the report's findings block (docs/report.md): a measure of
// scan a with the normal range for the child's age and sex, its z-score and
// percentile there, its severity class and one plain sentence. Numbers are
// NaN and texts empty where the measure has none (the sentence says why).
struct Finding {
  std::string measure;  // "CVAI", "cephalic index", "head circumference", ...
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;                                              // "%", "cm", "mm", "mL", "" (dimensionless)
  double normal_low = std::numeric_limits<double>::quiet_NaN();  // the normal range, in `unit`
  double normal_high = std::numeric_limits<double>::quiet_NaN();
  std::string normal_range;  // as read: "below 3.5 % (CHOA level 1)", "P3-P97 for girls of 5 months"
  double z = std::numeric_limits<double>::quiet_NaN();
  double percentile = std::numeric_limits<double>::quiet_NaN();
  std::string severity;  // "moderate (CHOA level 3)", "within P3-P97", ...
  bool outside_normal = false;
  std::string sentence;  // "Right posterior flattening, moderate: CVAI 7.4 % (CHOA level 3) ..."
  // With an atlas: the measure among the bin's members. For a measure with
  // no published range (PAS, AS) this range is its normal range.
  std::optional<BinPlacement> bin;
};
void to_json(nlohmann::json& j, const Finding& f);

// The deviation of a scan from an atlas bin's mean, on the atlas's vertices,
// and scan a's measures among the bin's members'.
struct AtlasComparison {
  std::string bin;
  int members = 0;
  int revision = 0;             // the bin's revision compared with (Atlas::revision)
  std::string revision_sha256;  // and its file's hash
  Atlas moved;                  // the atlas mean moved onto the scan (its vertex order kept)
  AtlasDeviation deviation;
  BinMemberMeasures member_measures;
  std::map<std::string, BinPlacement> ranges;  // by head_measure_values' names
};

// What metrics.json records beside the numbers: how the inputs are named
// and the settings that ran.
struct CompareRecord {
  // "sha256:<16 hex>" of each input file's content, or its path with
  // --keep-identifiers; b is "atlas (BIN)" (the store's path first with
  // --keep-identifiers) for an atlas comparison.
  std::string a, b;
  std::string atlas_store;                  // empty unless --keep-identifiers
  std::string input_frame;                  // --input-frame as given
  bool poor_registration_accepted = false;  // b did not land on a, and --accept-poor-registration went on
  Settings settings;                        // as resolved: metrics.json's "parameters"
};

// Wall-clock seconds of each step of run_compare, for the summary (a
// diagnostic: where a slow comparison spends its time; comparison.seconds
// splits `compare` further).
struct CompareRunSeconds {
  double read = 0.0;      // reading and placing the inputs in LPS (the automatic frame included)
  double compare = 0.0;   // compare_surfaces
  double atlas = 0.0;     // the atlas deviation and the bin's members
  double maps = 0.0;      // the VTP (and with --outputs all the PLYs and CSV)
  double pictures = 0.0;  // the rendered views and histograms
  double report = 0.0;    // metrics.json and report.html
  double pdf = 0.0;       // Chromium's report.pdf
  double dicom = 0.0;     // the DICOM objects (and their store)
  double total = 0.0;
};

struct CompareRun {
  Comparison comparison;
  std::optional<AtlasComparison> atlas;
  std::map<std::string, InputFrame> frames;  // "a", "b" (b absent with an atlas)
  std::map<std::string, UnitsResult> units;  // what each input file was read in
  // Scan a's texture (a textured capture), for the report's "as
  // photographed" colouring; a's per-vertex uv is its array kTextureUvArray.
  Texture a_texture;
  // Scan a's cephalic index on the reference curve for --age-months and
  // --sex (not placed, with the reason, when either is unknown).
  ReferencePlacement ci_reference;
  StandardMeasures standards;         // scan a's
  std::vector<Finding> findings;      // scan a's, in the report's order (comparison_findings)
  std::vector<std::string> pictures;  // file names in out_dir
  std::string pictures_skipped;       // why, when no picture was drawn
  CompareRecord record;
  std::optional<ResultsDicomRun> dicom;  // with --dicom-out
  CompareRunSeconds seconds;             // in the summary, not in metrics.json (written before the PDF)
};
// metrics.json: the scores, indices, DS, atlas deviation, frames, units,
// registration and its quality, the inputs' names and the settings.
void to_json(nlohmann::json& j, const CompareRun& r);

// The per-vertex (u, v) array a textured scan carries through the comparison.
inline constexpr const char* kTextureUvArray = "texture_uv";

// Reads, places, compares and writes every output of a comparison:
// a_features.vtp, b_features.vtp, a_/b_/dc_{k1,k2,H,K}.ply, per_vertex.csv,
// histogram PNGs, renderings, metrics.json, report.html and config.toml.
// Errors name the file of the surface they blame.
CompareRun run_compare(const CompareRequest& request, const Run& run);

// The findings block of a comparison: asymmetry (CVAI), head shape (CI),
// head circumference, the flatness and asymmetry scores, the volume above
// the measurement plane, and the deviation from the atlas mean or the change
// from b. `percentiles` bounds the normal range (P3-P97 by default).
std::vector<Finding> comparison_findings(const CompareRun& run, const StandardOptions& percentiles = {});

// The scan `a_head` against an atlas whose mean became `b_head` by the
// comparison's registration (b_head keeps the atlas's vertex order).
AtlasComparison compare_with_atlas(const Atlas& atlas, const std::string& bin, const Comparison& comparison,
                                   const AtlasOptions& options);

}  // namespace cranio
