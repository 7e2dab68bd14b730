// The resolved configuration of one cranio run: every stage's Options,
// filled from built-in defaults, then a preset, then an optional file.
#pragma once

#include <cranio/atlas.h>
#include <cranio/compare.h>
#include <cranio/core/config.h>
#include <cranio/core/mesh_info.h>
#include <cranio/fixtures.h>
#include <cranio/registration.h>
#include <cranio/segmentation.h>
#include <cranio/surface.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace cranio::app {

// `cranio demo`: what the main job generates and runs.
struct DemoOptions {
  int ct_phantoms = 4;            // CT phantom series written, segmented and merged into a demo atlas
  int heads = 4;                  // number of synthetic heads generated
  int vertices = 20000;           // approximate vertices per head
  double flatten_depth_mm = 5.0;  // depth of the flattened demo heads
  int seed = 7;

  template <class V>
  void visit(V& v) {
    v("ct_phantoms", ct_phantoms);
    v("heads", heads);
    v("vertices", vertices);
    v("flatten_depth_mm", flatten_depth_mm);
    v("seed", seed);
  }
};

struct Settings {
  MeshInfoOptions mesh_info;
  DemoOptions demo;
  CpdOptions registration;
  FeatureOptions features;
  CompareOptions compare;
  HeadOptions head;  // base head of the generators (demo, phantoms)
  ReadOptions dicom;
  HeadMaskOptions segmentation;
  HeadSurfaceOptions surface;
  CtPhantomOptions ct_phantom;
  AtlasOptions atlas;

  // Calls f(section_name, options) for every section, in file order.
  template <class F>
  void for_each_section(F&& f) {
    f("mesh_info", mesh_info);
    f("demo", demo);
    f("registration", registration);
    f("features", features);
    f("compare", compare);
    f("fixtures.head", head);
    f("dicom", dicom);
    f("segmentation", segmentation);
    f("iso_surface", surface.iso);
    f("cleanup", surface.cleanup);
    f("outer_shell", surface.outer_shell);
    f("smoothing", surface.smoothing);
    f("decimation", surface.decimation);
    f("atlas", atlas);
    f("fixtures.ct", ct_phantom);
  }
};

const std::map<std::string, std::string>& builtin_presets();

// Defaults <- preset (default "default") <- config file. Throws ConfigError
// for unknown presets, sections, keys and wrong value types.
Settings resolve_settings(const std::string& preset, const std::optional<std::filesystem::path>& config_file);

// The resolved settings as a config document (every key, every section).
ConfigDocument to_document(Settings settings, const std::string& source);

}  // namespace cranio::app
