#include "outputs.h"

#include <cranio/core/error.h>

#include <cranio/core/atomic_file.h>
#include <cranio/core/hash.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace cranio::pipeline_detail {

void colour_by(Mesh& m, const Eigen::VectorXd& c) {
  m.colors.resize(m.V.rows(), 3);
  // NaN (an atlas vertex the scan does not cover): neutral grey, no colour.
  const Eigen::Matrix<std::uint8_t, 1, 3> grey(160, 160, 160);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    m.colors.row(v) =
        std::isnan(c(v)) ? grey : (false_color(c(v)) * 255.0).array().round().cast<std::uint8_t>().transpose();
}

Eigen::VectorXd curvature_colour(const Eigen::VectorXd& k, double alpha, const CurvatureOptions& o) {
  Eigen::VectorXd c(k.size());
  for (Eigen::Index v = 0; v < k.size(); ++v) c(v) = normalised_curvature(k(v), alpha, o.negative_curvature);
  return c;
}

void make_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const int e = ec.value();
  if (!std::filesystem::is_directory(dir, ec)) throw_io_failure("cannot create the output folder", dir.string(), e);
}

std::string input_name(const std::string& path, bool keep_identifiers) {
  if (keep_identifiers) return path;
  namespace fs = std::filesystem;
  std::string content;
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(path))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) content += fs::relative(f, path).string() + '\0' + sha256_hex(read_file_bytes(f));
  } else {
    content = read_file_bytes(path);
  }
  return "sha256:" + sha256_hex(content).substr(0, 16);
}

}  // namespace cranio::pipeline_detail
