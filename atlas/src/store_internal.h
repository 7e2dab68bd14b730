// Shared by the store's init, add, read, check and rebuild (store_*.cpp):
// the catalog's bin rows, member poses, and durable steps.
#pragma once

#include <cranio/atlas.h>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "catalog.h"

namespace cranio::atlas_detail {

// Every parameter that changes a merge: [atlas] and its nested sections,
// except how the store writes ([atlas.store]) and its face cut.
std::string parameters_text(const AtlasOptions& o);

// One step of a durable update done: the file's data or the folder's
// entries synced (when the store is durable), then a crash point for the
// fault-injection test (core/durable.h).
void durable_step(const std::filesystem::path& path, const StoreOptions& s);

struct BinRow {
  bool exists = false;
  int members = 0, revision = 0;
  std::string mesh_file, mesh_sha256, parameters, statistic;
};

BinRow read_bin(Catalog& c, const std::string& name);

Atlas load_bin_atlas(const std::string& folder, const std::string& bin, const BinRow& b);

// The member surfaces of a bin, in merge order.
std::vector<Mesh> read_members(Catalog& c, const std::string& folder, const std::string& bin);

// A member's pose (its frame -> the atlas's) as 13 numbers: s, R row by row, t.
std::string pose_text(const Similarity& p);

Similarity parse_pose(const std::string& text, const std::string& folder);

std::vector<Similarity> read_poses(Catalog& c, const std::string& bin);

// The registration RMS of the bin's merged members (the first has none).
std::vector<double> read_member_rms(Catalog& c, const std::string& bin);

void store_poses(Catalog& c, const std::string& bin, const std::vector<Similarity>& poses);

void store_convergence(Catalog& c, const std::string& bin, int position, const MergeMeasures& m);

// Writes an atlas revision; returns (relative path, sha256).
std::pair<std::string, std::string> write_revision(const std::string& folder, const std::string& bin,
                                                   const Atlas& atlas, int revision, const StoreOptions& s);

// The bin is where the merge found it: no other process merged into it since.
bool unchanged(const BinRow& now, const BinRow& then);

void remove_quietly(const std::filesystem::path& p);

// True when the folder holds only what an init that was killed before its
// catalog was renamed into place leaves: the empty bins/ and surfaces/ folders
// and a partial catalog with its journal. Such a folder is taken as empty, so a rerun works.
bool left_by_an_interrupted_init(const std::filesystem::path& folder);

}  // namespace cranio::atlas_detail
