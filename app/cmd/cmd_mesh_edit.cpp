// `cranio mesh decimate|smooth|crop|transform <input> <output>`: flags set
// their settings section, one pipeline call, one line of result.
#include <memory>

#include "commands.h"
#include "mesh_tool_cli.h"

namespace cranio::app {
namespace {

Eigen::Vector3d triple(const std::vector<double>& v, std::size_t at) {
  return {v[at], v[at + 1], v[at + 2]};
}

void add_resampling_tools(CLI::App& mesh, Context& context) {
  struct DecimateArgs {
    MeshToolRequest rq;
    int vertices = 0, faces = 0;
  };
  auto d = std::make_shared<DecimateArgs>();
  auto* dec = add_mesh_tool(mesh, context, "decimate", "Quadric edge collapse to a vertex or face count", d->rq);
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
    print_mesh_tool_run(run_mesh_decimate(d->rq, context.run()), d->rq, context);
  });

  struct SmoothArgs {
    MeshToolRequest rq;
    std::string method;
    int iterations = -1;
  };
  auto s = std::make_shared<SmoothArgs>();
  auto* smooth = add_mesh_tool(mesh, context, "smooth", "Smooth vertex positions (Taubin keeps the volume)", s->rq);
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
    print_mesh_tool_run(run_mesh_smooth(s->rq, context.run()), s->rq, context);
  });
}

void add_geometry_tools(CLI::App& mesh, Context& context) {
  struct CropArgs {
    MeshCropRequest rq;
    std::vector<double> plane;
  };
  auto c = std::make_shared<CropArgs>();
  auto* crop =
      add_mesh_tool(mesh, context, "crop", "Keep the part above a plane (given, or through landmarks)", c->rq.io);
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
    print_mesh_tool_run(run_mesh_crop(c->rq, context.run()), c->rq.io, context);
  });

  auto t = std::make_shared<MeshTransformRequest>();
  t->frame.frame.clear();  // no default: a matrix or a frame must be named
  auto* tr = add_mesh_tool(mesh, context, "transform", "Apply a 4x4 matrix, or move into LPS by a frame", t->io);
  auto* om = tr->add_option("--matrix", t->matrix, "16 numbers row by row (inline or a file)");
  tr->add_option("--frame", t->frame.frame, "Any --input-frame value: LPS, RAS, ..., landmarks:FILE, auto")
      ->excludes(om);
  tr->add_option("--reference", t->frame.reference, "Reference head in LPS for --frame auto");
  tr->add_flag("--accept-low-confidence", t->frame.accept_low_confidence,
               "Go on when the automatic frame's confidence is low (otherwise exit 3)");
  tr->callback([&context, t] { print_mesh_tool_run(run_mesh_transform(*t, context.run()), t->io, context); });
}

}  // namespace

void add_mesh_edit_commands(CLI::App& mesh, Context& context) {
  add_resampling_tools(mesh, context);
  add_geometry_tools(mesh, context);
}

}  // namespace cranio::app
