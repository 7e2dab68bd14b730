// `rebuild_bin`: a bin re-merged from its recorded members, in order.
#include <cranio/atlas.h>
#include <cranio/core.h>
#include <cranio/core/durable.h>
#include <cranio/core/privacy.h>
#include <cranio/io.h>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "catalog.h"
#include "store_internal.h"
#include "stored_face.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

double rebuild_bin(const std::string& folder, const std::string& bin, const AtlasOptions& o) {
  Catalog c(folder, false, true, o.store);
  Transaction tx(c);
  const BinRow b = read_bin(c, bin);
  if (!b.exists)
    throw InputError("bin " + bin + " has no members", ErrorContext(folder, "", "--bin"),
                     "cranio atlas list shows the bins that have members");
  if (b.parameters != parameters_text(o))
    throw InputError("bin " + bin + " was built with other parameters", ErrorContext(folder, "", "[atlas]"),
                     "use the preset and config the bin was built with");
  const std::vector<Mesh> members = read_members(c, folder, bin);
  Atlas atlas;
  std::vector<MergeMeasures> measures;
  std::vector<Similarity> poses;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (i == 0) {
      atlas = start_atlas(members[i], o);
      MergeMeasures first;
      first.members = 1;
      measures.push_back(first);
    } else {
      measures.push_back(merge_into_atlas(atlas, members[i], o));
    }
    poses.push_back(measures.back().member_pose);
  }
  if (o.spread == AtlasSpread::SecondPass) measure_spread(atlas, members, poses, o);
  store_poses(c, bin, poses);
  double diff = std::numeric_limits<double>::infinity();
  std::error_code ec;
  if (fs::exists(fs::path(folder) / b.mesh_file, ec)) {
    const Mesh previous = read_mesh(fs::path(folder) / b.mesh_file);
    if (previous.V.rows() == atlas.mesh.V.rows()) diff = (previous.V - atlas.mesh.V).rowwise().norm().maxCoeff();
  }
  const auto [mesh_rel, mesh_sha] = write_revision(folder, bin, atlas, b.revision + 1, o.store);
  for (std::size_t i = 0; i < measures.size(); ++i) store_convergence(c, bin, static_cast<int>(i + 1), measures[i]);
  c.stmt("UPDATE bins SET revision = ?, mesh_file = ?, mesh_sha256 = ?, updated = ?, statistic = ? WHERE name = ?")
      .bind(1, b.revision + 1)
      .bind(2, mesh_rel)
      .bind(3, mesh_sha)
      .bind(4, now_utc())
      .bind(5, spread_name(atlas.statistic))
      .bind(6, bin)
      .step();
  tx.commit();
  remove_quietly(fs::path(folder) / b.mesh_file);
  return diff;
}

}  // namespace cranio
