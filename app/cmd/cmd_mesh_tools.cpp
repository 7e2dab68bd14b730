// `cranio mesh clean|fill-holes|decimate|smooth|outer-shell|crop|transform
// <input> <output>`: flags set their settings section, one pipeline call,
// one line of result.
#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.h"

namespace cranio::app {
namespace {

using ToolFn = MeshToolRun (*)(const MeshToolRequest&, const Run&);

CLI::App* tool(CLI::App& mesh, const char* name, const char* help, MeshToolRequest& rq) {
  auto* cmd = mesh.add_subcommand(name, help);
  cmd->add_option("input", rq.input, "Input mesh (PLY, OBJ, STL, OFF, VTP, VTK)")->required();
  cmd->add_option("output", rq.output, "Output mesh (.ply, .obj, .stl, .vtp, .vtk)")->required();
  cmd->add_flag("--ascii", rq.ascii, "Write ASCII PLY/STL instead of binary");
  return cmd;
}

void print(const MeshToolRun& r, const MeshToolRequest& rq, Context& context) {
  const auto& in = r.summary["in"];
  const auto& out = r.summary["out"];
  std::printf("%s %s: %lld -> %lld vertices, %lld -> %lld faces, %lld -> %lld boundary edges -> %s\n",
              r.summary["operation"].get<std::string>().c_str(), rq.input.c_str(), in["vertices"].get<long long>(),
              out["vertices"].get<long long>(), in["faces"].get<long long>(), out["faces"].get<long long>(),
              in["boundary_edges"].get<long long>(), out["boundary_edges"].get<long long>(), rq.output.c_str());
  for (const auto& [key, value] : r.summary["report"].items())
    if (!value.is_object()) std::printf("  %s: %s\n", key.c_str(), value.dump().c_str());
  context.write_summary(r.summary);
}

Eigen::Vector3d triple(const std::vector<double>& v, std::size_t at) {
  return {v[at], v[at + 1], v[at + 2]};
}

void add_repair_tools(CLI::App& mesh, Context& context) {
  struct CleanArgs {
    MeshToolRequest rq;
    double min_fraction = -1.0;
  };
  auto c = std::make_shared<CleanArgs>();
  auto* clean = tool(mesh, "clean",
                     "Merge duplicate vertices; drop degenerate faces, small components, isolated "
                     "vertices; repair non-manifold edges and vertices",
                     c->rq);
  clean->add_option("--min-component-fraction", c->min_fraction,
                    "Keep every component with at least this share of the faces (default: the largest only)");
  clean->callback([&context, c] {
    if (c->min_fraction >= 0.0) {
      context.settings().surface.cleanup.keep_largest_component = false;
      context.settings().surface.cleanup.min_component_fraction = c->min_fraction;
      context.flagged("--min-component-fraction");
    }
    print(run_mesh_clean(c->rq, context.run()), c->rq, context);
  });

  struct FillArgs {
    MeshToolRequest rq;
    double max_perimeter = -1.0;
    bool flat = false;
  };
  auto f = std::make_shared<FillArgs>();
  auto* fill = tool(mesh, "fill-holes", "Close holes up to a perimeter with faired patches", f->rq);
  fill->add_option("--max-perimeter-mm", f->max_perimeter, "Longest hole boundary filled (default [fill_holes])");
  fill->add_flag("--flat", f->flat, "Leave the patches flat (no fairing)");
  fill->callback([&context, f] {
    if (f->max_perimeter >= 0.0) {
      context.settings().fill_holes.max_perimeter_mm = f->max_perimeter;
      context.flagged("--max-perimeter-mm");
    }
    if (f->flat) {
      context.settings().fill_holes.fair = false;
      context.flagged("--flat");
    }
    print(run_mesh_fill_holes(f->rq, context.run()), f->rq, context);
  });

  auto o = std::make_shared<MeshToolRequest>();
  auto* shell = tool(mesh, "outer-shell", "Keep the faces seen from outside (ambient occlusion, thesis 4.2.2)", *o);
  shell->callback([&context, o] { print(run_mesh_outer_shell(*o, context.run()), *o, context); });
}

void add_resampling_tools(CLI::App& mesh, Context& context) {
  struct DecimateArgs {
    MeshToolRequest rq;
    int vertices = 0, faces = 0;
  };
  auto d = std::make_shared<DecimateArgs>();
  auto* dec = tool(mesh, "decimate", "Quadric edge collapse to a vertex or face count", d->rq);
  auto* ov = dec->add_option("--vertices", d->vertices, "Target vertex count");
  dec->add_option("--faces", d->faces, "Target face count")->excludes(ov);
  dec->callback([&context, d] {
    DecimationOptions& o = context.settings().surface.decimation;
    if (d->vertices > 0) {
      o.target_vertices = d->vertices;
      o.target_faces = 0;
      context.flagged("--vertices");
    }
    if (d->faces > 0) {
      o.target_faces = d->faces;
      context.flagged("--faces");
    }
    print(run_mesh_decimate(d->rq, context.run()), d->rq, context);
  });

  struct SmoothArgs {
    MeshToolRequest rq;
    std::string method;
    int iterations = -1;
  };
  auto s = std::make_shared<SmoothArgs>();
  auto* smooth = tool(mesh, "smooth", "Smooth vertex positions (Taubin keeps the volume)", s->rq);
  smooth->add_option("--method", s->method, "taubin, laplacian or windowed-sinc (default [smoothing])")
      ->check(CLI::IsMember({"taubin", "laplacian", "windowed-sinc", "windowed_sinc"}));
  smooth->add_option("--iterations", s->iterations, "Iterations (default [smoothing])");
  smooth->callback([&context, s] {
    SmoothingOptions& o = context.settings().surface.smoothing;
    if (!s->method.empty()) {
      o.method = s->method == "taubin"      ? SmoothingMethod::Taubin
                 : s->method == "laplacian" ? SmoothingMethod::Laplacian
                                            : SmoothingMethod::WindowedSinc;
      context.flagged("--method");
    }
    if (s->iterations >= 0) {
      o.iterations = s->iterations;
      context.flagged("--iterations");
    }
    print(run_mesh_smooth(s->rq, context.run()), s->rq, context);
  });
}

void add_geometry_tools(CLI::App& mesh, Context& context) {
  struct CropArgs {
    MeshCropRequest rq;
    std::vector<double> plane;
  };
  auto c = std::make_shared<CropArgs>();
  auto* crop = tool(mesh, "crop", "Keep the part above a plane (given, or through landmarks)", c->rq.io);
  auto* op = crop->add_option("--plane", c->plane, "px,py,pz,nx,ny,nz: a point and the normal of the kept side")
                 ->delimiter(',')
                 ->expected(6);
  crop->add_option("--landmarks", c->rq.landmarks, "Landmark file: the least-squares plane through its points")
      ->excludes(op);
  crop->add_option("--names", c->rq.names, "Landmarks to fit the plane through (default: all)")->delimiter(',');
  crop->add_flag("--keep-below", c->rq.keep_below, "Keep the other side");
  crop->callback([&context, c] {
    if (c->plane.size() == 6) {
      c->rq.point = triple(c->plane, 0);
      c->rq.normal = triple(c->plane, 3);
    }
    print(run_mesh_crop(c->rq, context.run()), c->rq.io, context);
  });

  auto t = std::make_shared<MeshTransformRequest>();
  t->frame.frame.clear();  // no default: a matrix or a frame must be named
  auto* tr = tool(mesh, "transform", "Apply a 4x4 matrix, or move into LPS by a frame", t->io);
  auto* om = tr->add_option("--matrix", t->matrix, "16 numbers row by row (inline or a file)");
  tr->add_option("--frame", t->frame.frame, "Any --input-frame value: LPS, RAS, ..., landmarks:FILE, auto")
      ->excludes(om);
  tr->add_option("--reference", t->frame.reference, "Reference head in LPS for --frame auto");
  tr->add_flag("--accept-low-confidence", t->frame.accept_low_confidence,
               "Go on when the automatic frame's confidence is low (otherwise exit 3)");
  tr->callback([&context, t] { print(run_mesh_transform(*t, context.run()), t->io, context); });
}

}  // namespace

void add_mesh_tool_commands(CLI::App& mesh, Context& context) {
  add_repair_tools(mesh, context);
  add_resampling_tools(mesh, context);
  add_geometry_tools(mesh, context);
}

}  // namespace cranio::app
