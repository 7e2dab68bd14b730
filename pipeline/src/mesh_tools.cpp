// `cranio mesh clean|fill-holes|decimate|smooth|outer-shell|crop|transform`:
// the MeshLab steps of the thesis's workflow (section 4.2) as commands,
// each one stage function between a read and an atomic write.
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cctype>
#include <cmath>
#include <functional>
#include <sstream>

#include "outputs.h"

namespace cranio {
namespace {

// Arrays that are functions of the geometry: stale once vertices move.
const std::vector<std::string> kGeometryArrays = {"Normals", "area", "k1", "k2", "H", "K"};

nlohmann::json counts(const MeshInfo& mi) {
  nlohmann::json j = {{"vertices", mi.vertices},
                      {"faces", mi.faces},
                      {"boundary_edges", mi.boundary_edges},
                      {"non_manifold_edges", mi.non_manifold_edges},
                      {"components", mi.components},
                      {"area_mm2", mi.area_mm2}};
  j["volume_mm3"] = mi.volume_mm3 ? nlohmann::json(*mi.volume_mm3) : nlohmann::json();
  return j;
}

// Read, operate, write, record: what every mesh tool shares.
// What became of a textured input's texture: kept where the faces are the
// input's (or the same faces moved), else baked into the vertex colours.
std::string keep_texture(const Mesh& in, Mesh& out) {
  if (!in.has_uv()) return "none";
  if (out.has_uv()) return "kept";
  if (out.F.rows() == in.F.rows() && out.F == in.F) {
    out.texture = in.texture;
    return "kept";
  }
  if (carry_face_texture(in, out)) return "kept";
  return in.has_texture() ? "baked into the vertex colours (the operation makes new faces)"
                          : "dropped (the operation makes new faces)";
}

MeshToolRun apply_tool(const MeshToolRequest& rq, const Run& run, const std::string& operation,
                       const std::function<Mesh(const Mesh&, nlohmann::json&)>& op) {
  require_input_path(rq.input, "input");
  require_mesh_output(rq.output, "output");
  SurfaceInput read = read_surface(rq.input, run);
  if (!rq.texture_image.empty()) attach_texture_image(read.mesh, rq.texture_image);
  const Mesh& in = read.mesh;
  run.info(operation + ": " + std::to_string(in.num_vertices()) + " vertices, " + std::to_string(in.num_faces()) +
           " faces");
  MeshToolRun out;
  out.operation = operation;
  out.input = rq.input;
  out.output = rq.output.string();
  out.report = nlohmann::json::object();
  try {
    out.mesh = op(in, out.report);
  } catch (const InputError& e) {
    if (e.context().file.empty()) throw with_file(e, rq.input);
    throw;
  }
  if (out.mesh.F.rows() == 0)
    throw InputError(operation + " left no faces", {rq.input, {}, operation},
                     "check the operation's settings (a plane or target that removes everything)");
  out.texture = keep_texture(in, out.mesh);
  if (in.has_texture() && out.mesh.has_texture() && !is_obj(rq.output))
    out.texture =
        "baked into the vertex colours (" + rq.output.extension().string() + " keeps no texture image; write .obj)";
  if (in.has_uv() && out.texture != "kept") run.notify(rq.output.filename().string() + ": texture " + out.texture);
  write_mesh(out.mesh, rq.output, {rq.ascii});
  record_config(run, rq.output);
  out.in = mesh_info(in);
  out.out = mesh_info(out.mesh);
  out.units = read.units;
  return out;
}

Eigen::Vector3d fit_landmark_plane(const LandmarkSet& set, const std::vector<std::string>& names, Eigen::Vector3d& n,
                                   const std::string& file) {
  std::vector<Eigen::Vector3d> pts;
  for (const Landmark& l : set.points) {
    if (!names.empty()) {
      bool wanted = false;
      for (const std::string& w : names)
        wanted = wanted || normalised_landmark_name(w) == normalised_landmark_name(l.name);
      if (!wanted) continue;
    }
    pts.push_back(l.position);
  }
  if (pts.size() < 3)
    throw InputError("a crop plane needs at least 3 landmarks, found " + std::to_string(pts.size()),
                     {file, {}, "--names"}, "name three or more landmarks of the file");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  if (!(es.eigenvalues()(1) > 1e-6 * es.eigenvalues()(2)))
    throw InputError("the crop landmarks lie on a line", {file, {}, "--names"});
  n = es.eigenvectors().col(0);
  return c;
}

Eigen::Matrix4d parse_matrix(const std::string& text) {
  std::string numbers = text;
  std::error_code ec;
  if (std::filesystem::is_regular_file(text, ec)) numbers = read_file_bytes(text);
  for (char& c : numbers)
    if (c == ',' || c == ';' || c == '[' || c == ']') c = ' ';
  std::istringstream in(numbers);
  std::vector<double> v;
  double x = 0.0;
  while (in >> x) v.push_back(x);
  if (!in.eof() || v.size() != 16)
    throw InputError("a transform needs 16 numbers (a 4x4 matrix, row by row)", {{}, {}, "--matrix"},
                     "pass them inline, separated by spaces or commas, or as a file");
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
  if (!M.allFinite() || (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    throw InputError("the matrix's last row must be 0 0 0 1 (an affine map)", {{}, {}, "--matrix"});
  if (std::abs(M.topLeftCorner<3, 3>().determinant()) < 1e-12)
    throw InputError("the matrix is singular", {{}, {}, "--matrix"});
  return M;
}

}  // namespace

bool is_obj(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj";
}

void attach_texture_image(Mesh& mesh, const std::filesystem::path& image) {
  std::string ext = image.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".jpeg") ext = ".jpg";
  if (ext != ".png" && ext != ".jpg")
    throw InputError("a texture image must be PNG or JPEG", {image.string(), {}, "--texture"});
  if (!mesh.has_uv())
    throw InputError("the mesh has no texture coordinates to map the image with", {image.string(), {}, "--texture"},
                     "give a mesh with texture coordinates (OBJ vt, VTK TCoords)");
  mesh.texture.image = read_file_bytes(image.string());
  mesh.texture.image_extension = ext;
  mesh.colors = texture_colors(mesh);
  if (mesh.colors.rows() == 0)
    throw InputError("cannot decode the texture image", {image.string(), {}, "--texture"}, "give a PNG or JPEG file");
}

MeshInfoRun run_mesh_info(const std::string& input, const Run& run) {
  require_input_path(input, "mesh");
  SurfaceInput in = read_surface(input, run);
  MeshInfoRun out;
  out.file = input;
  out.info = mesh_info(in.mesh, run.settings.mesh_info);
  out.units = in.units;
  return out;
}

void to_json(nlohmann::json& j, const MeshInfoRun& r) {
  j = mesh_info_json(r.info);
  j["file"] = r.file;
  j["input_units"] = units_json(r.units);
}

void to_json(nlohmann::json& j, const MeshToolRun& r) {
  j = {{"operation", r.operation}, {"in", counts(r.in)},   {"out", counts(r.out)},
       {"report", r.report},       {"texture", r.texture}, {"input_units", units_json(r.units)}};
}

std::string mesh_tool_text(const MeshToolRun& r) {
  std::string out =
      strf("%s %s: %lld -> %lld vertices, %lld -> %lld faces, %lld -> %lld boundary edges -> %s\n", r.operation.c_str(),
           r.input.c_str(), static_cast<long long>(r.in.vertices), static_cast<long long>(r.out.vertices),
           static_cast<long long>(r.in.faces), static_cast<long long>(r.out.faces),
           static_cast<long long>(r.in.boundary_edges), static_cast<long long>(r.out.boundary_edges), r.output.c_str());
  for (const auto& [key, value] : r.report.items())
    if (!value.is_object()) out += "  " + key + ": " + value.dump() + "\n";
  return out;
}

std::string mesh_convert_text(const MeshToolRun& r) {
  return strf("%s: %lld vertices, %lld faces, texture %s -> %s\n", r.input.c_str(),
              static_cast<long long>(r.mesh.num_vertices()), static_cast<long long>(r.mesh.num_faces()),
              r.texture.c_str(), r.output.c_str());
}

MeshToolRun run_mesh_convert(const MeshToolRequest& rq, const Run& run) {
  return apply_tool(rq, run, "convert", [](const Mesh& m, nlohmann::json&) { return m; });
}

MeshToolRun run_mesh_clean(const MeshToolRequest& rq, const Run& run) {
  return apply_tool(rq, run, "clean", [&](const Mesh& m, nlohmann::json& rep) {
    CleanupReport r;
    Mesh out = cleanup_mesh(m, run.settings.surface.cleanup, &r);
    rep = {{"degenerate_faces_removed", r.degenerate_faces_removed},
           {"non_manifold_vertices_split", r.non_manifold_vertices_split},
           {"non_manifold_faces_removed", r.non_manifold_faces_removed},
           {"components_removed", r.components_removed},
           {"component_faces_removed", r.component_faces_removed},
           {"isolated_vertices_removed", r.isolated_vertices_removed}};
    return out;
  });
}

MeshToolRun run_mesh_fill_holes(const MeshToolRequest& rq, const Run& run) {
  return apply_tool(rq, run, "fill_holes", [&](const Mesh& m, nlohmann::json& rep) {
    HoleFillingReport r;
    Mesh out = fill_holes(m, run.settings.fill_holes, &r);
    rep = {{"holes_found", r.holes_found},         {"holes_filled", r.holes_filled},
           {"vertices_added", r.vertices_added},   {"faces_added", r.faces_added},
           {"filled_area_mm2", r.filled_area_mm2}, {"open_perimeters_mm", r.open_perimeters_mm}};
    return out;
  });
}

MeshToolRun run_mesh_decimate(const MeshToolRequest& rq, const Run& run) {
  const DecimationOptions& o = run.settings.surface.decimation;
  if (o.target_vertices <= 0 && o.target_faces <= 0)
    throw InputError("no decimation target", {rq.input, {}, "--vertices"}, "pass --vertices N or --faces N");
  return apply_tool(rq, run, "decimate", [&](const Mesh& m, nlohmann::json& rep) {
    Mesh out = decimate_mesh(m, o);
    rep = {{"target_vertices", o.target_vertices}, {"target_faces", o.target_faces}};
    return out;
  });
}

MeshToolRun run_mesh_smooth(const MeshToolRequest& rq, const Run& run) {
  return apply_tool(rq, run, "smooth", [&](const Mesh& m, nlohmann::json& rep) {
    Mesh out = smooth_mesh(m, run.settings.surface.smoothing);
    for (const std::string& name : kGeometryArrays) out.arrays.erase(name);
    rep = {{"max_displacement_mm", (out.V - m.V).rowwise().norm().maxCoeff()},
           {"arrays_dropped_as_stale", kGeometryArrays}};
    return out;
  });
}

MeshToolRun run_mesh_outer_shell(const MeshToolRequest& rq, const Run& run) {
  return apply_tool(rq, run, "outer_shell", [&](const Mesh& m, nlohmann::json& rep) {
    OuterShellOptions o = run.settings.surface.outer_shell;
    o.enabled = true;  // the command is the step
    OuterShellReport r;
    Mesh oriented = m;
    orient_outward(oriented);
    Mesh out = outer_shell(oriented, o, &r);
    rep = {{"faces_rejected", r.faces_rejected},
           {"faces_readmitted", r.faces_readmitted},
           {"faces_disconnected", r.faces_disconnected},
           {"rays", r.rays}};
    return out;
  });
}

MeshToolRun run_mesh_crop(const MeshCropRequest& rq, const Run& run) {
  Eigen::Vector3d point, normal;
  std::string how;
  if (!rq.landmarks.empty()) {
    if (rq.point || rq.normal) throw InputError("give a plane or landmarks, not both", {rq.io.input, {}, "--plane"});
    point = fit_landmark_plane(read_landmarks(rq.landmarks), rq.names, normal, rq.landmarks);
    if (normal.z() < 0) normal = -normal;  // towards the file's +z
    how = "landmarks";
  } else {
    if (!rq.point || !rq.normal)
      throw InputError("no crop plane", {rq.io.input, {}, "--plane"},
                       "pass --plane px,py,pz,nx,ny,nz (the kept side is the one the normal points to) or "
                       "--landmarks FILE");
    point = *rq.point;
    normal = *rq.normal;
    how = "plane";
  }
  if (rq.keep_below) normal = -normal;
  return apply_tool(rq.io, run, "crop", [&](const Mesh& m, nlohmann::json& rep) {
    Mesh out = crop_by_plane(m, point, normal);
    const Eigen::Vector3d n = normal.normalized();
    rep = {{"plane_from", how},
           {"point", {point.x(), point.y(), point.z()}},
           {"normal", {n.x(), n.y(), n.z()}},
           {"faces_removed", m.num_faces() - out.num_faces()}};
    return out;
  });
}

MeshToolRun run_mesh_transform(const MeshTransformRequest& rq, const Run& run) {
  if (rq.matrix.empty() && rq.frame.frame.empty())
    throw InputError("no transform given", {rq.io.input, {}, "--matrix"}, "pass --matrix M (4x4) or --frame F");
  if (rq.matrix.empty()) {
    // A frame: the same placement as --input-frame, written out.
    return apply_tool(rq.io, run, "transform", [&](const Mesh& m, nlohmann::json& rep) {
      PlacedSurface p = place_input(m, rq.io.input, rq.frame, run);
      rep = {{"frame", input_frame_json(p.frame)}};
      return p.mesh;
    });
  }
  const Eigen::Matrix4d M = parse_matrix(rq.matrix);
  return apply_tool(rq.io, run, "transform", [&](const Mesh& m, nlohmann::json& rep) {
    const Eigen::Matrix3d A = M.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = M.topRightCorner<3, 1>();
    Mesh out = m;
    out.V = (m.V * A.transpose()).rowwise() + t.transpose();
    if (A.determinant() < 0) flip_faces(out);
    // Normals turn by the inverse transpose; lengths and curvatures keep
    // their meaning only under a rigid map.
    const Eigen::Matrix3d N = A.inverse().transpose();
    const bool rigid = (A.transpose() * A - Eigen::Matrix3d::Identity()).norm() < 1e-9;
    for (const std::string& name : kGeometryArrays) {
      auto it = out.arrays.find(name);
      if (it == out.arrays.end()) continue;
      if (name == "Normals" && it->second.cols() == 3) {
        it->second = it->second * N.transpose();
        it->second.rowwise().normalize();
      } else if (!rigid) {
        out.arrays.erase(it);
      }
    }
    rep = {{"determinant", A.determinant()}, {"rigid", rigid}};
    return out;
  });
}

}  // namespace cranio
