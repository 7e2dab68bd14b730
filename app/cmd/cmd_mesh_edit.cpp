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
  };
  auto d = std::make_shared<DecimateArgs>();
  auto* dec = add_mesh_tool(mesh, context, "decimate", "Quadric edge collapse to a vertex or face count", d->rq);
  auto* ov = add_setting<int>(dec, context, "--vertices", "Target vertex count", [](Settings& s, const int& n) {
               s.surface.decimation.target_vertices = n;
               s.surface.decimation.target_faces = 0;
             })->check(CLI::PositiveNumber);
  add_setting<int>(dec, context, "--faces", "Target face count",
                   [](Settings& s, const int& n) { s.surface.decimation.target_faces = n; })
      ->check(CLI::PositiveNumber)
      ->excludes(ov);
  dec->callback([&context, d] { print_mesh_tool_run(run_mesh_decimate(d->rq, context.run()), context); });

  struct SmoothArgs {
    MeshToolRequest rq;
  };
  auto s = std::make_shared<SmoothArgs>();
  auto* smooth = add_mesh_tool(mesh, context, "smooth", "Smooth vertex positions (Taubin keeps the volume)", s->rq);
  add_setting<std::string>(smooth, context, "--method", "taubin, laplacian or windowed-sinc (default [smoothing])",
                           [](Settings& st, const std::string& m) {
                             st.surface.smoothing.method = m == "taubin"      ? SmoothingMethod::Taubin
                                                           : m == "laplacian" ? SmoothingMethod::Laplacian
                                                                              : SmoothingMethod::WindowedSinc;
                           })
      ->check(CLI::IsMember({"taubin", "laplacian", "windowed-sinc", "windowed_sinc"}));
  add_setting<int>(smooth, context, "--iterations", "Iterations (default [smoothing])", [](Settings& st, const int& n) {
    st.surface.smoothing.iterations = n;
  })->check(CLI::NonNegativeNumber);
  smooth->callback([&context, s] { print_mesh_tool_run(run_mesh_smooth(s->rq, context.run()), context); });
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
    print_mesh_tool_run(run_mesh_crop(c->rq, context.run()), context);
  });

  auto t = std::make_shared<MeshTransformRequest>();
  t->frame.frame.clear();  // no default: a matrix or a frame must be named
  auto* tr = add_mesh_tool(mesh, context, "transform", "Apply a 4x4 matrix, or move into LPS by a frame", t->io);
  auto* om = tr->add_option("--matrix", t->matrix, "16 numbers row by row (inline or a file)");
  add_frame_options(tr, t->frame, "--frame")->excludes(om);
  tr->callback([&context, t] { print_mesh_tool_run(run_mesh_transform(*t, context.run()), context); });
}

}  // namespace

void add_mesh_edit_commands(CLI::App& mesh, Context& context) {
  add_resampling_tools(mesh, context);
  add_geometry_tools(mesh, context);
}

}  // namespace cranio::app
