// The key file and the store's record of its key (pseudonym_key.cpp),
// shared by init, rekey and check.
#pragma once

#include <cranio/atlas.h>

#include <filesystem>
#include <string>
#include <vector>

#include "catalog.h"

namespace cranio::atlas_detail {

// The keys of a key file, oldest first. Throws EnvironmentError when it is
// missing or unreadable, or when users outside its owner and group can read it.
std::vector<std::string> read_key_file(const std::filesystem::path& file);
// Writes the keys to the file, 0600 (0640 with group): a new file (without
// replacing one that appeared meanwhile: then false), or in place of the old one.
bool write_key_file(const std::filesystem::path& file, const std::vector<std::string>& keys, bool group, bool replace);
// 32 bytes from the kernel's random source.
std::string new_random_key();

// The store's record of its key, in `meta`: how many keys its pseudonyms are
// hashed under, their check value, and the legacy salt they start from.
struct KeyRecord {
  int layers = 0;  // 0: a store from before keyed pseudonyms
  std::string check, legacy_salt;
};
KeyRecord read_key_record(Catalog& c);
void write_key_record(Catalog& c, const PseudonymKey& key);
// The check value a store records for its key.
std::string key_check_value(const PseudonymKey& key);

// One rehash of a stored key under one more key, in the key's own form.
std::string rehash_subject(const std::string& key, const std::string& stored);
std::string rehash_ledger(const std::string& key, const std::string& stored);
// A stored subject key that is a pseudonym ("S-" and 16 hex digits), not a
// content-derived key or an identifier kept as given.
bool is_subject_pseudonym(const std::string& stored);

}  // namespace cranio::atlas_detail
