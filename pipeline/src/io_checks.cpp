// Fail fast: every command checks its input and output paths before any
// work, so that a mistyped output name costs a second, not the run.
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>

namespace cranio {
namespace fs = std::filesystem;
namespace {

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The folder a new file or folder would go into: it must exist (or, for
// folders cranio creates, its nearest existing ancestor must) and be
// writable.
void require_writable_parent(const fs::path& target, const std::string& flag, bool create_parents) {
  const char* what = create_parents ? "cannot create the output folder" : "cannot write the file";
  fs::path parent = target.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (create_parents)
    while (!fs::exists(parent, ec) && parent.has_parent_path() && parent != parent.parent_path())
      parent = parent.parent_path();
  if (!fs::exists(parent, ec))
    throw InputError("the folder " + parent.string() + " does not exist", {target.string(), {}, flag},
                     "create it first, or write the output elsewhere");
  if (!fs::is_directory(parent, ec))
    throw InputError(parent.string() + " is not a folder", {target.string(), {}, flag},
                     "write the output into a folder");
  if (::access(parent.c_str(), W_OK) != 0) throw_io_failure(what, target.string(), errno);
}

}  // namespace

void require_input_path(const std::string& path, const std::string& flag) {
  std::error_code ec;
  if (path.empty()) throw InputError("no input given", {{}, {}, flag}, "name the input file or folder");
  if (!fs::exists(path, ec)) throw InputError("file not found", {path, {}, flag}, "check the path");
}

void require_output_file(const fs::path& output, const std::string& flag, const std::vector<std::string>& extensions) {
  if (output.empty()) return;
  const std::string ext = lower_extension(output);
  if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
    std::string list;
    for (const std::string& e : extensions) list += (list.empty() ? "" : ", ") + e;
    throw InputError(ext.empty() ? "the output name has no extension" : "cannot write the output format '" + ext + "'",
                     {output.string(), {}, flag}, "name the output with one of " + list);
  }
  std::error_code ec;
  if (fs::is_directory(output, ec))
    throw InputError("the output is a folder", {output.string(), {}, flag}, "name a file");
  require_writable_parent(output, flag, false);
}

void require_mesh_output(const fs::path& output, const std::string& flag) {
  require_output_file(output, flag, {".ply", ".obj", ".stl", ".vtp", ".vtk"});
}

void require_output_folder(const fs::path& folder, const std::string& flag) {
  std::error_code ec;
  if (folder.empty()) throw InputError("no output folder given", {{}, {}, flag}, "pass -o DIR");
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    throw InputError("the output is a file, not a folder", {folder.string(), {}, flag}, "name a folder");
  if (fs::is_directory(folder, ec)) {
    if (::access(folder.c_str(), W_OK) != 0)
      throw_io_failure("cannot write into the output folder", folder.string(), errno);
    return;
  }
  require_writable_parent(folder, flag, true);
}

SurfaceInput read_surface(const std::string& file, const Run& run, const MeshReadOptions& options,
                          const std::string& role) {
  SurfaceInput in;
  in.mesh = read_mesh(file, options);
  in.units = scale_to_millimetres(in.mesh, run.settings.input, file, role);
  if (in.units.scale != 1.0) run.notify(fs::path(file).filename().string() + ": " + units_text(in.units));
  return in;
}

nlohmann::json units_json(const UnitsResult& u) {
  return {{"units", u.units}, {"scale_to_mm", u.scale}, {"recognised", u.recognised}, {"across", u.across}};
}

}  // namespace cranio
