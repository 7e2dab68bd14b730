// CT (DICOM folder or volume file) -> outer skin surface: the segmentation
// and surface stages chained with the run's settings.
#include <cranio/core.h>
#include <cranio/core/privacy.h>
#include <cranio/core/text_format.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <sys/resource.h>

#include <chrono>
#include <sstream>

namespace cranio {

nlohmann::json slice_spacing_json(const SliceSpacing& s) {
  return {{"min", s.min_mm},
          {"max", s.max_mm},
          {"resampled", s.resampled},
          {"grid_mm", s.grid_mm},
          {"runs", s.runs},
          {"source_slices", s.source_slices},
          {"gaps_interpolated", s.gaps_interpolated}};
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kB
}

CtSurface ct_to_surface(const std::string& input, const std::string& series_uid, const Run& run) {
  const auto t0 = std::chrono::steady_clock::now();
  run.info("reading the volume");  // no path: logs name no patient
  ReadOptions read_options = volume_read_options(run.settings);
  read_options.series_uid = series_uid;
  return surface_from_volume(read_volume(input, read_options), run, t0);
}

ReadOptions volume_read_options(const Settings& settings) {
  ReadOptions o = settings.dicom;
  o.resample_spacing_mm = settings.segmentation.resample_spacing_mm;
  return o;
}

CtSurface surface_from_volume(VolumeRead read, const Run& run, std::chrono::steady_clock::time_point t0) {
  const Settings& s = run.settings;
  const auto progress = [&](const std::string& line) { run.info(line); };
  CtSurface out;
  out.read = std::move(read);
  for (const std::string& w : out.read.warnings) run.notify("warning: " + w);
  const Volume& v = out.read.volume;
  {
    std::ostringstream m;
    m << "read " << v.size[0] << "x" << v.size[1] << "x" << v.size[2] << " voxels in " << out.read.seconds << " s";
    progress(m.str());
  }
  HeadMask mask = head_mask(out.read, s.segmentation);
  progress("head mask: " + std::to_string(mask.voxels_in_mask) + " voxels, " + std::to_string(mask.components_removed) +
           " components removed");
  // The full volume is no longer needed; the cropped copy lives in `mask`.
  out.read.volume.voxels.clear();
  out.read.volume.voxels.shrink_to_fit();
  out.seconds_mask = mask.seconds_threshold + mask.seconds_components + mask.seconds_closing + mask.seconds_fill;
  out.surface = extract_head_surface(mask.volume, mask.mask, mask.lower, s.surface);
  for (const StageReport& r : out.surface.stages)
    progress(r.stage + ": " + std::to_string(r.faces_after) + " faces (" + std::to_string(r.seconds) + " s)");

  out.mask = std::move(mask);
  out.mask.volume = Volume{};  // the stats stay, the voxels go
  out.mask.mask.clear();
  out.mask.mask.shrink_to_fit();
  out.closing_radii_mm = s.segmentation.closing_radii_mm;
  out.cavities_filled = s.segmentation.fill_cavities;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.peak_rss_mib = peak_rss_mib();
  return out;
}

CtSurface run_surface(const SurfaceRequest& request, const Run& run) {
  require_input_path(request.input, "input");
  require_mesh_output(request.output, "--output");
  CtSurface r = ct_to_surface(request.input, request.series_uid, run);
  write_mesh(r.surface.mesh, request.output);
  record_config(run, request.output);
  r.output = request.output.filename().string();
  if (request.keep_identifiers) {
    r.output = request.output.string();
    r.input = request.input;
    r.series_uid = r.read.series.uid;
  }
  return r;
}

void to_json(nlohmann::json& j, const CtSurface& r) {
  nlohmann::json vol = {{"dimensions", {r.read.volume.size[0], r.read.volume.size[1], r.read.volume.size[2]}},
                        {"spacing_mm", {r.read.volume.spacing[0], r.read.volume.spacing[1], r.read.volume.spacing[2]}},
                        {"origin_mm", {r.read.volume.origin[0], r.read.volume.origin[1], r.read.volume.origin[2]}},
                        {"value_range", {r.read.value_min, r.read.value_max}},
                        {"values_are_hu", r.read.values_are_hu},
                        {"gantry_tilt_deg", r.read.gantry_tilt_deg},
                        {"slice_spacing", slice_spacing_json(r.read.slice_spacing)},
                        {"seconds_read", r.read.seconds}};
  nlohmann::json stages = nlohmann::json::array();
  stages.push_back({{"stage", "read"}, {"seconds", r.read.seconds}});
  stages.push_back({{"stage", "threshold"}, {"seconds", r.mask.seconds_threshold}});
  stages.push_back({{"stage", "components"}, {"seconds", r.mask.seconds_components}});
  stages.push_back({{"stage", "closing"}, {"seconds", r.mask.seconds_closing}});
  if (r.cavities_filled) stages.push_back({{"stage", "fill_cavities"}, {"seconds", r.mask.seconds_fill}});
  for (const StageReport& st : r.surface.stages)
    stages.push_back(
        {{"stage", st.stage}, {"faces", st.faces_after}, {"faces_removed", st.faces_removed}, {"seconds", st.seconds}});
  const CleanupReport& c = r.surface.cleanup;
  const OuterShellReport& o = r.surface.outer_shell;
  // No path or UID by default (run_surface adds them on request): the
  // series is named by a hash of its UID.
  j = {{"source", r.read.source},
       {"series_key", r.read.series.uid.empty() ? std::string() : series_key(r.read.series.uid)},
       {"modality", r.read.modality},
       {"slices", r.read.series.slices},
       {"volume", vol},
       {"thresholds",
        {{"lower", r.mask.lower},
         {"upper", r.mask.upper},
         {"method", r.mask.threshold_method},
         {"units", r.read.values_are_hu ? "HU" : "volume values"}}},
       {"iso_value", r.surface.iso_value},
       {"structuring_element",
        {{"shape", "ellipsoid"}, {"radii_mm", r.closing_radii_mm}, {"radii_voxels", r.mask.closing_radii_voxels}}},
       {"mask",
        {{"voxels_thresholded", r.mask.voxels_thresholded},
         {"voxels", r.mask.voxels_in_mask},
         {"components_found", r.mask.components_found},
         {"components_removed", r.mask.components_removed},
         {"voxels_removed", r.mask.voxels_removed},
         {"voxels_filled", r.mask.voxels_filled}}},
       {"cleanup",
        {{"degenerate_faces_removed", c.degenerate_faces_removed},
         {"non_manifold_vertices_split", c.non_manifold_vertices_split},
         {"non_manifold_faces_removed", c.non_manifold_faces_removed},
         {"components_removed", c.components_removed},
         {"component_faces_removed", c.component_faces_removed},
         {"isolated_vertices_removed", c.isolated_vertices_removed}}},
       {"outer_shell",
        {{"faces_rejected", o.faces_rejected},
         {"faces_readmitted", o.faces_readmitted},
         {"faces_disconnected", o.faces_disconnected},
         {"faces_removed", o.faces_rejected - o.faces_readmitted + o.faces_disconnected},
         {"rays", o.rays}}},
       {"stages", stages},
       {"slice_spacing", slice_spacing_json(r.read.slice_spacing)},
       {"warnings", r.read.warnings},
       {"vertices", r.surface.mesh.V.rows()},
       {"faces", r.surface.mesh.F.rows()},
       {"seconds", r.seconds},
       {"peak_rss_mib", r.peak_rss_mib}};
  if (!r.output.empty()) j["output"] = r.output;
  if (!r.input.empty()) j["input"] = r.input;
  if (!r.series_uid.empty()) j["series_uid"] = r.series_uid;
}

std::string surface_text(const CtSurface& r, const SurfaceRequest& request) {
  return strf("%s: %lld vertices, %lld faces in %.1f s (peak %.0f MiB) -> %s\n", request.input.c_str(),
              static_cast<long long>(r.surface.mesh.V.rows()), static_cast<long long>(r.surface.mesh.F.rows()),
              r.seconds, r.peak_rss_mib, request.output.string().c_str());
}

}  // namespace cranio
