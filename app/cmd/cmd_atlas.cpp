// `cranio atlas init|add|list|check|show|export|rebuild`: the normative
// atlas store (thesis chapter 4; docs/atlas.md).
#include <cranio/atlas.h>
#include <cranio/core.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "../ct_to_surface.h"
#include "commands.h"

namespace cranio::app {
namespace {

namespace fs = std::filesystem;

bool is_mesh_file(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".off" || ext == ".vtp" || ext == ".vtk";
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json measures_json(const MergeMeasures& m) {
  return {{"members", m.members},
          {"d_coordinate_mm", m.d_coordinate},
          {"d_normal_rad", m.d_normal},
          {"d_mean_curvature", m.d_mean},
          {"d_gaussian_curvature", m.d_gaussian},
          {"registration_rms_mm", m.registration_rms},
          {"registration_converged", m.registration_converged},
          {"registration_iterations", m.registration_iterations},
          {"seconds", m.seconds}};
}

void print_convergence(const BinSummary& b) {
  std::printf("bin %s: %d members, revision %d, updated %s\n", b.name.c_str(), b.members, b.revision,
              b.updated.c_str());
  std::printf("%6s %12s %12s %14s %14s %8s %5s\n", "member", "coordinate", "normal", "mean_curv", "gauss_curv",
              "rms_mm", "conv");
  for (const MergeMeasures& m : b.convergence) {
    if (m.members == 1) {
      std::printf("%6d %12s %12s %14s %14s %8s %5s\n", 1, "template", "-", "-", "-", "-", "-");
      continue;
    }
    std::printf("%6d %12.5f %12.5f %14.4e %14.4e %8.3f %5s\n", m.members, m.d_coordinate, m.d_normal, m.d_mean,
                m.d_gaussian, m.registration_rms, m.registration_converged ? "yes" : "no");
  }
}

}  // namespace

void add_atlas_commands(CLI::App& app, Context& context) {
  auto* atlas = app.add_subcommand("atlas", "Normative atlases per age/sex bin: build, inspect, export");
  atlas->require_subcommand(1);
  auto store = std::make_shared<std::string>();

  auto* init = atlas->add_subcommand("init", "Create an empty atlas store");
  init->add_option("store", *store, "Folder to create")->required();
  init->callback([&context, store] {
    init_store(*store, context.settings().atlas);
    std::printf("created atlas store %s\n", store->c_str());
  });

  struct AddArgs {
    std::string input, sex, subject, series;
    double age = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::string> modalities;
  };
  auto a = std::make_shared<AddArgs>();
  auto* add = atlas->add_subcommand("add", "Merge one normal head (surface or CT) into its bin");
  add->add_option("store", *store, "Atlas store")->required();
  add->add_option("input", a->input, "Surface mesh, or a CT (DICOM folder or volume file)")->required();
  add->add_option("--age-months", a->age, "Age at the scan in months (default: from DICOM)");
  add->add_option("--sex", a->sex, "F or M (default: from DICOM)")->check(CLI::IsMember({"F", "M"}));
  add->add_option("--subject", a->subject, "Pseudonymous subject key (never a name or patient ID)");
  add->add_option("--series", a->series, "SeriesInstanceUID, when the folder holds several");
  add->add_option("--allow-modality", a->modalities, "Also read this modality");
  add->callback([&context, store, a] {
    Settings s = context.settings();
    AddRequest req;
    req.source = a->input;
    req.subject = a->subject;
    req.software_version = version();
    Mesh surface;
    std::error_code ec;
    if (!fs::is_directory(a->input, ec) && is_mesh_file(a->input)) {
      surface = read_mesh(a->input);
      req.content_hash = sha256_hex(file_bytes(a->input));
    } else {
      s.dicom.series_uid = a->series;
      for (const std::string& m : a->modalities) s.dicom.allowed_modalities += "," + m;
      CtSurface cs = ct_to_surface(a->input, s, [&](const std::string& line) { context.info(line); });
      surface = std::move(cs.surface.mesh);
      // A scan is identified by the content of its files, in slice order.
      std::string digest;
      if (cs.read.source == "dicom") {
        for (const std::string& f : cs.read.series.files) digest += sha256_hex(file_bytes(f));
      } else {
        digest = file_bytes(a->input);
      }
      req.content_hash = sha256_hex(digest);
      req.age_months = cs.read.demographics.age_months;
      req.sex = cs.read.demographics.sex;
    }
    if (!std::isnan(a->age)) req.age_months = a->age;
    if (!a->sex.empty()) req.sex = a->sex;
    if (req.subject.find_first_of("^") != std::string::npos)
      throw InputError("subject keys must be pseudonyms, not DICOM person names", {"", "", "--subject"});
    const AddResult r = add_to_store(*store, surface, req, s.atlas, s.registration, s.features);
    if (r.members == 1) {
      std::printf("bin %s: started with this surface as its template (%lld vertices)\n", r.bin.c_str(),
                  static_cast<long long>(surface.V.rows()));
    } else {
      std::printf(
          "bin %s: member %d merged in %.2f s (registration rms %.3f mm, %s); change: coordinate %.4f mm, normal "
          "%.4f rad\n",
          r.bin.c_str(), r.members, r.measures.seconds, r.measures.registration_rms,
          r.measures.registration_converged ? "converged" : "NOT converged", r.measures.d_coordinate,
          r.measures.d_normal);
    }
    context.write_summary({{"bin", r.bin}, {"members", r.members}, {"measures", measures_json(r.measures)}});
  });

  auto* list = atlas->add_subcommand("list", "Bins with member counts, last update and convergence");
  list->add_option("store", *store, "Atlas store")->required();
  list->callback([&context, store] {
    nlohmann::json j = {{"bins", nlohmann::json::array()}};
    std::printf("%-10s %8s %9s %-21s %14s\n", "bin", "members", "revision", "updated", "last_change_mm");
    for (const BinSummary& b : list_store(*store)) {
      const double last = b.convergence.empty() ? 0.0 : b.convergence.back().d_coordinate;
      std::printf("%-10s %8d %9d %-21s %14.5f\n", b.name.c_str(), b.members, b.revision, b.updated.c_str(), last);
      nlohmann::json conv = nlohmann::json::array();
      for (const MergeMeasures& m : b.convergence) conv.push_back(measures_json(m));
      j["bins"].push_back({{"bin", b.name},
                           {"members", b.members},
                           {"revision", b.revision},
                           {"updated", b.updated},
                           {"convergence", conv}});
    }
    context.write_summary(j);
  });

  auto* check = atlas->add_subcommand("check", "Integrity check: exit 0 when consistent, 3 when not");
  check->add_option("store", *store, "Atlas store")->required();
  check->callback([&context, store] {
    const CheckReport r = check_store(*store);
    for (const std::string& p : r.problems) std::printf("problem: %s\n", p.c_str());
    context.write_summary({{"consistent", r.consistent}, {"problems", r.problems}, {"orphan_files", r.orphan_files}});
    if (!r.consistent)
      throw InputError("the store is inconsistent: " + r.problems.front() +
                           (r.problems.size() > 1 ? " (and " + std::to_string(r.problems.size() - 1) + " more)" : ""),
                       ErrorContext(*store), "restore from a backup, or rebuild the bins named");
    std::printf("store %s is consistent (%d orphan files from interrupted updates, ignored)\n", store->c_str(),
                r.orphan_files);
  });

  auto bin = std::make_shared<std::string>();
  auto* show = atlas->add_subcommand("show", "A bin's convergence table (thesis Table 4.1)");
  show->add_option("store", *store, "Atlas store")->required();
  show->add_option("--bin", *bin, "Bin name, e.g. F_3-6m")->required();
  show->callback([&context, store, bin] {
    (void)parse_bin(*bin, context.settings().atlas);
    const BinSummary b = show_bin(*store, *bin);
    print_convergence(b);
    nlohmann::json conv = nlohmann::json::array();
    for (const MergeMeasures& m : b.convergence) conv.push_back(measures_json(m));
    context.write_summary({{"bin", b.name}, {"members", b.members}, {"convergence", conv}});
  });

  auto out = std::make_shared<std::string>();
  auto* exp = atlas->add_subcommand("export", "Write a bin's atlas (mean, std, count arrays)");
  exp->add_option("store", *store, "Atlas store")->required();
  exp->add_option("--bin", *bin, "Bin name")->required();
  exp->add_option("-o,--output", *out, "Mesh file (.vtp keeps the arrays)")->required();
  exp->callback([&context, store, bin, out] {
    (void)parse_bin(*bin, context.settings().atlas);
    const Atlas at = load_atlas(*store, *bin);
    write_mesh(atlas_to_mesh(at), *out);
    std::printf("bin %s: %d members, %lld vertices -> %s\n", bin->c_str(), at.members,
                static_cast<long long>(at.mesh.V.rows()), out->c_str());
  });

  auto* rebuild = atlas->add_subcommand("rebuild", "Re-merge a bin from its recorded members, in order");
  rebuild->add_option("store", *store, "Atlas store")->required();
  rebuild->add_option("--bin", *bin, "Bin name")->required();
  rebuild->callback([&context, store, bin] {
    const Settings& s = context.settings();
    (void)parse_bin(*bin, s.atlas);
    const double diff = rebuild_bin(*store, *bin, s.atlas, s.registration, s.features);
    std::printf("bin %s rebuilt; largest vertex difference to the previous revision %.3g mm\n", bin->c_str(), diff);
    context.write_summary({{"bin", *bin}, {"max_difference_mm", diff}});
  });
}

}  // namespace cranio::app
