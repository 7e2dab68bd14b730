// `cranio demo`: the project's main job on generated and bundled data.
// It grows with every stage: CT phantoms written as DICOM and turned into
// skin surfaces, synthetic infant heads with known shape changes, their
// registration and comparison, and the bundled real template.
#include <cranio/atlas.h>
#include <cranio/compare.h>
#include <cranio/core.h>
#include <cranio/fixtures.h>
#include <cranio/registration.h>
#include <cranio/segmentation.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "../ct_to_surface.h"
#include "commands.h"

#ifndef CRANIO_SHARED_DATA_DIR
#define CRANIO_SHARED_DATA_DIR ""
#endif

namespace cranio::app {
namespace {

struct Variant {
  const char* name;
  const char* description;
};

// Four kinds of head, cycled when more heads are asked for.
constexpr Variant kVariants[] = {
    {"normal", "symmetric head"},
    {"left_anterior_flat", "left frontal flattening"},
    {"right_posterior_flat", "right posterior flattening, 0.3 mm noise"},
    {"scan_like", "open base, two holes, 0.2 mm noise, random pose (like a 3dMD capture)"},
};

HeadOptions variant_options(const Settings& s, int i) {
  HeadOptions o = s.head;
  o.vertices = s.demo.vertices;
  o.seed = s.demo.seed + i;
  switch (i % 4) {
    case 1:
      o.flatten_region = "left_anterior";
      o.flatten_depth_mm = s.demo.flatten_depth_mm;
      break;
    case 2:
      o.flatten_region = "right_posterior";
      o.flatten_depth_mm = s.demo.flatten_depth_mm;
      o.noise_mm = 0.3;
      break;
    case 3:
      o.open_base = true;
      o.holes = 2;
      o.noise_mm = 0.2;
      o.random_pose = true;
      break;
    default:
      break;
  }
  return o;
}

}  // namespace

void add_demo_command(CLI::App& app, Context& context) {
  auto* demo = app.add_subcommand("demo", "Run the main job on generated and bundled data");
  auto out_dir = std::make_shared<std::string>("cranio-demo");
  demo->add_option("-o,--out", *out_dir, "Output folder (created if missing)")->capture_default_str();
  demo->callback([&context, out_dir] {
    namespace fs = std::filesystem;
    const auto t0 = std::chrono::steady_clock::now();
    const Settings& s = context.settings();
    if (s.demo.heads < 1 || s.demo.heads > 100)
      throw ConfigError("heads must be in [1, 100]", {{}, {}, "[demo] heads"});
    const fs::path dir = *out_dir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir)) throw InputError("cannot create output folder", {dir.string()}, "check permissions");

    nlohmann::json summary;
    summary["output"] = dir.string();
    std::printf("cranio %s demo: synthetic infant heads -> %s\n\n", version(), dir.string().c_str());
    std::printf("%-22s %8s %8s %5s %8s %10s %11s %6s\n", "head", "vertices", "faces", "comp", "boundary", "area_cm2",
                "volume_ml", "CI");
    std::optional<HeadResult> normal, flat, scan;
    for (int i = 0; i < s.demo.heads; ++i) {
      const Variant& v = kVariants[i % 4];
      const std::string name = std::string(v.name) + (i >= 4 ? "_" + std::to_string(i / 4) : "");
      const HeadResult head = infant_head(variant_options(s, i));
      const MeshInfo mi = mesh_info(head.mesh, s.mesh_info);
      const MeshInfo clean = mesh_info(head.clean, s.mesh_info);
      const Eigen::Vector3d ext = clean.bbox_max - clean.bbox_min;
      const double ci = 100.0 * ext.x() / ext.y();
      write_mesh(head.mesh, dir / (name + ".ply"));
      write_mesh(head.clean, dir / (name + "_clean.vtp"));
      std::printf("%-22s %8lld %8lld %5lld %8lld %10.1f %11s %6.1f\n", name.c_str(),
                  static_cast<long long>(mi.vertices), static_cast<long long>(mi.faces),
                  static_cast<long long>(mi.components), static_cast<long long>(mi.boundary_edges), mi.area_mm2 / 100.0,
                  mi.volume_mm3 ? std::to_string(*mi.volume_mm3 / 1000.0).substr(0, 7).c_str() : "open", ci);
      nlohmann::json h = mesh_info_json(mi);
      h["name"] = name;
      h["description"] = v.description;
      h["cephalic_index_clean"] = ci;
      h["file"] = (dir / (name + ".ply")).string();
      summary["heads"].push_back(h);
      if (i == 0) normal = head;
      if (i == 1) flat = head;
      if (i == 3) scan = head;
    }

    // Registration: the scan-like capture (random pose, open base, holes,
    // noise) back onto the normal head; the pose is known exactly.
    if (normal && scan) {
      const RegistrationResult r = register_cpd(scan->mesh.V, normal->clean.V, s.registration);
      const Similarity truth = scan->pose.inverse();
      const double rot = Eigen::AngleAxisd(r.similarity.R.transpose() * truth.R).angle() * 180.0 / 3.141592653589793;
      std::printf("\nregistration (%s CPD) of scan_like onto normal: %d iterations, %s, %.2f s\n",
                  mode_name(r.mode).c_str(), r.iterations, r.converged ? "converged" : "not converged", r.seconds);
      std::printf("  rotation error %.3f deg, scale %.4f (true %.4f), rms %.3f mm\n", rot, r.similarity.scale,
                  truth.scale, r.rms);
      nlohmann::json reg = registration_json(r);
      reg["rotation_error_deg"] = rot;
      summary["registration"] = reg;
    }

    // Comparison (thesis chapter 3): the normal head against the one with
    // left frontal flattening.
    if (normal && flat) {
      const Comparison c = compare_surfaces(normal->clean, flat->clean, s.compare, s.registration, s.features);
      std::printf("\ncomparison normal vs left_anterior_flat (%s registration, rms %.3f mm):\n",
                  mode_name(c.registration.mode).c_str(), c.registration.rms);
      std::printf("  AS %+.4f -> %+.4f (negative: left flatter), CI %.1f -> %.1f, CVAI %.2f -> %.2f\n", c.a_scores.AS,
                  c.b_scores.AS, c.a_indices.cephalic_index, c.b_indices.cephalic_index, c.a_indices.cvai,
                  c.b_indices.cvai);
      for (std::size_t t = 0; t < c.changed.thresholds.size(); ++t)
        std::printf("  DS(t=%.2f): max %.4f min %.4f mean %.4f gaussian %.4f\n", c.changed.thresholds[t],
                    c.changed.ds[t][0], c.changed.ds[t][1], c.changed.ds[t][2], c.changed.ds[t][3]);
      summary["comparison"] = {{"AS_a", c.a_scores.AS}, {"AS_b", c.b_scores.AS}, {"DS_mean_0.25", c.changed.ds[0][2]}};
    }

    // CT: phantom series written through DCMTK, then the surface pipeline;
    // each surface is checked against the phantom's analytic skin.
    std::printf("\nCT phantoms -> outer skin surface (DICOM series written, read back, segmented):\n");
    std::printf("%-14s %6s %9s %9s %12s %12s %8s\n", "phantom", "tilt", "vertices", "faces", "mean|d|_mm", "p99|d|_mm",
                "seconds");
    // The phantom surfaces also build a demo atlas store (bin F_3-6m from
    // the DICOM PatientAge and PatientSex); one extra phantom, flattened,
    // is then compared against it.
    const fs::path store = dir / "atlas_store";
    fs::remove_all(store, ec);
    init_store(store.string(), s.atlas);
    std::vector<Mesh> phantom_surfaces;
    for (int i = 0; i <= s.demo.ct_phantoms; ++i) {
      CtPhantomOptions po = s.ct_phantom;
      po.columns = po.rows = 160;
      po.slices = 100;
      po.spacing_mm = {1.1, 1.1, 1.6};
      po.tilt_deg = i == 1 ? 15.0 : 0.0;
      po.seed = s.demo.seed + i;
      po.head_length_mm *= 1.0 + 0.03 * (i - 1.5);  // a few sizes and shapes
      po.head_width_mm *= 1.0 - 0.015 * (i - 1.5);
      const CtPhantom p = ct_phantom(po);
      const std::string name = "ct_phantom_" + std::to_string(i + 1);
      DicomWriteOptions w;
      w.seed = po.seed;
      w.reverse_instance_numbers = i == 1;
      fs::remove_all(dir / name, ec);
      write_dicom_series(p.hu, (dir / name).string(), w);
      CtSurface cs = ct_to_surface((dir / name).string(), s, [&](const std::string& line) { context.info(line); });
      const Mesh& m = cs.surface.mesh;
      std::vector<double> d(static_cast<std::size_t>(m.V.rows()));
      for (Eigen::Index v = 0; v < m.V.rows(); ++v) d[static_cast<std::size_t>(v)] = p.truth.skin_distance(m.V.row(v));
      std::sort(d.begin(), d.end());
      double mean = 0.0;
      for (double x : d) mean += x / static_cast<double>(d.size());
      const double p99 = d[static_cast<std::size_t>(0.99 * static_cast<double>(d.size()))];
      write_mesh(m, dir / (name + "_surface.ply"));
      std::printf("%-14s %6.1f %9lld %9lld %12.3f %12.3f %8.2f\n", name.c_str(), po.tilt_deg,
                  static_cast<long long>(m.V.rows()), static_cast<long long>(m.F.rows()), mean, p99,
                  cs.summary["seconds"].get<double>());
      cs.summary["mean_abs_distance_to_truth_mm"] = mean;
      cs.summary["p99_abs_distance_to_truth_mm"] = p99;
      summary["ct_phantoms"].push_back(cs.summary);
      if (i == s.demo.ct_phantoms) {
        phantom_surfaces.push_back(m);  // kept out of the atlas: the patient
        continue;
      }
      AddRequest req;
      req.source = (dir / name).string();
      std::string digest;
      for (const std::string& f : cs.read.series.files) digest += f;  // names are random per series: unique
      req.content_hash = sha256_hex(digest);
      req.age_months = cs.read.demographics.age_months;
      req.sex = cs.read.demographics.sex;
      req.software_version = version();
      add_to_store(store.string(), m, req, s.atlas, s.registration, s.features);
    }
    if (!phantom_surfaces.empty()) {
      const BinSummary bin = list_store(store.string()).front();
      std::printf("\natlas store %s: bin %s, %d members; merge changes (mm):", store.string().c_str(), bin.name.c_str(),
                  bin.members);
      for (const MergeMeasures& mm : bin.convergence)
        if (mm.members > 1) std::printf(" %.3f", mm.d_coordinate);
      std::printf("\n");
      // The patient: right-posterior flattening of 5 mm (cos^2 profile, 45 degrees wide).
      Mesh patient = phantom_surfaces.front();
      const Eigen::RowVector3d c = patient.V.colwise().mean();
      const Eigen::RowVector3d dir_rp = Eigen::RowVector3d(-1.0, 1.0, 0.3).normalized();  // LPS: right, posterior
      for (Eigen::Index v = 0; v < patient.V.rows(); ++v) {
        const Eigen::RowVector3d u = (patient.V.row(v) - c).normalized();
        const double ang = std::acos(std::clamp(u.dot(dir_rp), -1.0, 1.0));
        const double w = ang < 0.785 ? std::pow(std::cos(ang / 0.785 * 1.5707963), 2) : 0.0;
        patient.V.row(v) -= 5.0 * w * u;
      }
      write_mesh(patient, dir / "patient_flattened.ply");
      Atlas at = load_atlas(store.string(), bin.name);
      at.mesh.frame = Frame::Lps;
      const Comparison cmp = compare_surfaces(patient, at.mesh, s.compare, s.registration, s.features);
      Atlas moved = at;
      moved.mesh.V = cmp.b_head.V;
      const AtlasDeviation dev = atlas_deviation(moved, cmp.a_head, s.atlas);
      Eigen::Index deepest = 0;
      const double peak = dev.signed_distance_mm.minCoeff(&deepest);
      Mesh out = atlas_to_mesh(moved);
      out.arrays["signed_distance_mm"] = dev.signed_distance_mm;
      out.arrays["z"] = dev.z;
      write_mesh(out, dir / "patient_vs_atlas.vtp");
      std::printf(
          "patient (5 mm right-posterior flattening) vs atlas: most negative signed distance %.2f mm, lowest z %.1f\n",
          peak, dev.z.minCoeff());
      summary["atlas"] = {{"bin", bin.name},
                          {"members", bin.members},
                          {"patient_min_signed_distance_mm", peak},
                          {"patient_min_z", dev.z.minCoeff()}};
    }

    // Real data: the bundled infant template, when the shared folder is present.
    const fs::path template_path = fs::path(CRANIO_SHARED_DATA_DIR) / "infant-template" / "CutExternalHeadSurface.vtp";
    if (fs::exists(template_path, ec)) {
      const MeshInfo mi = mesh_info(read_mesh(template_path), s.mesh_info);
      std::printf("\nreal infant template (%s):\n%s", template_path.string().c_str(), mesh_info_text(mi).c_str());
      summary["infant_template"] = mesh_info_json(mi);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary["seconds"] = seconds;
    std::printf("\nwrote %d heads (PLY as generated, VTP clean) in %.2f s\n", s.demo.heads, seconds);
    write_text_atomically(dir / "summary.json", summary.dump(2) + "\n");
    context.record_config(dir);
    context.write_summary(summary);
  });
}

}  // namespace cranio::app
