// Shared pieces of the CT-surface tests: phantom series on disk, the whole
// pipeline with given settings, and surface metrics against ground truth.
#pragma once

#include <cranio/core.h>
#include <cranio/segmentation.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <filesystem>
#include <string>

namespace cranio::test {

struct CtRun {
  VolumeRead read;
  HeadMask mask;
  HeadSurface surface;
};

// read_volume -> head_mask -> extract_head_surface with default options.
CtRun run_ct_pipeline(const std::string& input, const ReadOptions& read = {}, const HeadMaskOptions& mask = {},
                      const HeadSurfaceOptions& surface = {});

// Vertices whose incident faces do not form a single fan.
long long non_manifold_vertices(const Mesh& mesh);

// Unsigned distance from p to the nearest triangle of `mesh`, exact for
// triangles incident to the nearest `candidates` vertices.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const Mesh& mesh);
  ~SurfaceDistance();
  double operator()(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  Impl* impl_;
};

// Per-face area (mm^2).
Eigen::VectorXd face_areas(const Mesh& mesh);

}  // namespace cranio::test
