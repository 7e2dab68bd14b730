// `cranio mesh decimate` against MeshLab's quadric edge collapse, both as
// whole processes on the same PLY file in the same run:
// the thesis's 165k -> 16k faces, and 1 M -> 100k.
//   build/bench/bench_decimate_vs_meshlab [runs]
// MeshLab is Debian's `meshlab` package, run as `meshlabserver` under
// `xvfb-run`; when it is missing the MeshLab column is skipped, visibly.
// Each time is the best of `runs` (default 3) wall-clock process times;
// beside it, the output's face count and the mean and maximum distance of
// the input's vertices to the output surface (mm).
#include <cranio/core.h>
#include <cranio/core/closest_point.h>
#include <cranio/io.h>
#include <cranio/synth.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "process_seconds.h"

namespace {
using namespace cranio;
namespace fs = std::filesystem;

struct Accuracy {
  long long faces = 0;
  double mean_mm = 0.0, max_mm = 0.0;
};

// How far the input's vertices lie from the decimated surface: both tools
// keep (cranio) or move (MeshLab's optimal placement) vertices, so the
// distance of the output's vertices to the input would say nothing.
Accuracy accuracy(const Mesh& input, const fs::path& output) {
  const Mesh out = read_mesh(output);
  // Many candidates: a decimated flat region has long triangles whose
  // corners are far from the query.
  const ClosestPoint cp(out, 64);
  Accuracy a;
  a.faces = out.F.rows();
  for (Eigen::Index v = 0; v < input.V.rows(); ++v) {
    const Eigen::Vector3d p = input.V.row(v).transpose();
    const double d = (cp(p) - p).norm();
    a.mean_mm += d;
    a.max_mm = std::max(a.max_mm, d);
  }
  a.mean_mm /= static_cast<double>(std::max<Eigen::Index>(1, input.V.rows()));
  return a;
}

void write_mlx(const fs::path& file, long long faces) {
  std::ofstream f(file);
  f << "<!DOCTYPE FilterScript>\n<FilterScript>\n"
       " <filter name=\"Simplification: Quadric Edge Collapse Decimation\">\n"
       "  <Param type=\"RichInt\" value=\""
    << faces
    << "\" name=\"TargetFaceNum\"/>\n"
       "  <Param type=\"RichFloat\" value=\"0\" name=\"TargetPerc\"/>\n"
       "  <Param type=\"RichFloat\" value=\"0.3\" name=\"QualityThr\"/>\n"
       "  <Param type=\"RichBool\" value=\"true\" name=\"PreserveBoundary\"/>\n"
       "  <Param type=\"RichFloat\" value=\"1\" name=\"BoundaryWeight\"/>\n"
       "  <Param type=\"RichBool\" value=\"false\" name=\"PreserveNormal\"/>\n"
       "  <Param type=\"RichBool\" value=\"false\" name=\"PreserveTopology\"/>\n"
       "  <Param type=\"RichBool\" value=\"true\" name=\"OptimalPlacement\"/>\n"
       "  <Param type=\"RichBool\" value=\"false\" name=\"PlanarQuadric\"/>\n"
       "  <Param type=\"RichFloat\" value=\"0.001\" name=\"PlanarWeight\"/>\n"
       "  <Param type=\"RichBool\" value=\"false\" name=\"QualityWeight\"/>\n"
       "  <Param type=\"RichBool\" value=\"true\" name=\"AutoClean\"/>\n"
       "  <Param type=\"RichBool\" value=\"false\" name=\"Selected\"/>\n"
       " </filter>\n</FilterScript>\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines appear as the cases finish
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const fs::path dir = fs::temp_directory_path() / "cranio_bench_decimate";
  fs::create_directories(dir);
  const bool meshlab = std::system("command -v meshlabserver > /dev/null 2>&1 && command -v xvfb-run > /dev/null") == 0;
  if (!meshlab)
    std::printf("SKIPPED MeshLab: meshlabserver or xvfb-run not installed (bash scripts/bootstrap bench)\n");
  std::printf("%-16s %-8s %9s %9s %10s %10s\n", "case", "tool", "seconds", "faces", "mean mm", "max mm");
  struct Case {
    const char* name;
    int vertices;
    long long target;
  };
  for (const Case c : {Case{"165k -> 16k", 82500, 16000}, Case{"1M -> 100k", 500000, 100000}}) {
    HeadOptions o;
    o.vertices = c.vertices;
    const Mesh head = infant_head(o).clean;
    const fs::path in = dir / ("in_" + std::to_string(c.vertices) + ".ply");
    write_mesh(head, in);
    std::printf("%-16s input: %lld vertices, %lld faces\n", c.name, static_cast<long long>(head.V.rows()),
                static_cast<long long>(head.F.rows()));
    const fs::path ours = dir / "cranio_out.ply", theirs = dir / "meshlab_out.ply";
    double best = 1e300;
    for (int r = 0; r < runs; ++r) {
      const double s = cranio::bench::process_seconds(std::string(CRANIO_BINARY) + " mesh decimate --faces " +
                                                      std::to_string(c.target) + " '" + in.string() + "' '" +
                                                      ours.string() + "' > /dev/null");
      if (s < 0) {
        std::printf("%-16s cranio mesh decimate failed\n", c.name);
        return 1;
      }
      best = std::min(best, s);
    }
    const Accuracy a = accuracy(head, ours);
    std::printf("%-16s %-8s %9.3f %9lld %10.4f %10.4f\n", c.name, "cranio", best, a.faces, a.mean_mm, a.max_mm);
    if (!meshlab) continue;
    const fs::path mlx = dir / "decimate.mlx";
    write_mlx(mlx, c.target);
    double best_ml = 1e300;
    for (int r = 0; r < runs && best_ml >= 0; ++r)
      best_ml = std::min(
          best_ml, cranio::bench::process_seconds("xvfb-run -a meshlabserver -i '" + in.string() + "' -o '" +
                                                  theirs.string() + "' -s '" + mlx.string() + "' > /dev/null 2>&1"));
    if (best_ml < 0 || !fs::exists(theirs)) {
      std::printf("%-16s %-8s failed (meshlabserver returned an error)\n", c.name, "MeshLab");
      continue;
    }
    const Accuracy m = accuracy(head, theirs);
    std::printf("%-16s %-8s %9.3f %9lld %10.4f %10.4f\n", c.name, "MeshLab", best_ml, m.faces, m.mean_mm, m.max_mm);
    std::printf("%-16s ratio MeshLab / cranio: %.1f\n", c.name, best_ml / best);
    fs::remove(theirs);
  }
  return 0;
}
