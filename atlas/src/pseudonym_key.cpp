// Keyed pseudonyms: HMAC-SHA256 under keys kept in a file outside the store
// (docs/conventions.md, "Pseudonyms"). A store's pseudonyms are hashed under
// each of its keys in turn, oldest first, so that a rotation rehashes the
// stored keys under the new key without the IDs they came from.
#include "pseudonym_key.h"

#include <cranio/core/error.h>
#include <cranio/core/hash.h>
#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cranio {
namespace fs = std::filesystem;

namespace atlas_detail {
namespace {

constexpr const char* kMagic = "cranio-pseudonym-key 1";
constexpr const char* kCheckText = "cranio key check";

std::string subject_form(const std::string& hex) {
  return "S-" + hex.substr(0, 16);
}

[[noreturn]] void key_file_failure(const fs::path& file, const std::string& what, int e) {
  throw EnvironmentError(what + ": " + std::strerror(e), ErrorContext(file.string(), "", "", "key file"),
                         "check the key file's folder and its permissions");
}

std::string meta_value(Catalog& c, const std::string& key) {
  Stmt q = c.stmt("SELECT value FROM meta WHERE key = ?");
  q.bind(1, key);
  return q.step() ? q.text(0) : std::string();
}

void set_meta(Catalog& c, const std::string& key, const std::string& value) {
  c.stmt("INSERT INTO meta(key, value) VALUES (?, ?) ON CONFLICT(key) DO UPDATE SET value = excluded.value")
      .bind(1, key)
      .bind(2, value)
      .step();
}

std::string from_hex(const std::string& hex) {
  std::string out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

bool is_hex(const std::string& s, std::size_t n) {
  return s.size() == n && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

// The pseudonym of `text` in a form: its first hash is the legacy salted
// SHA-256 (migrated stores) or the first key's HMAC; each later key rehashes it.
std::string layered(const PseudonymKey& k, const std::string& text, std::string (*form)(const std::string&)) {
  if (k.keys.empty()) throw ComputationError("no pseudonym key was given", ErrorContext("", "", "", "key file"));
  std::size_t i = 0;
  std::string s =
      k.legacy_salt.empty() ? form(hmac_sha256_hex(k.keys[i++], text)) : form(sha256_hex(k.legacy_salt + "\n" + text));
  for (; i < k.keys.size(); ++i) s = form(hmac_sha256_hex(k.keys[i], s));
  return s;
}

std::string ledger_form(const std::string& hex) {
  return hex;
}

}  // namespace

std::vector<std::string> read_key_file(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    if (errno != ENOENT) key_file_failure(file, "cannot read the store's key file", errno);
    throw EnvironmentError(
        "the store's key file is missing", ErrorContext(file.string(), "", "", "key file"),
        "restore it from its backup, or set [privacy] key_file to where it is. Without it the store can be read, "
        "compared against and added to without --subject, but no subject or study can be linked "
        "(docs/conventions.md, Pseudonyms)");
  }
  if ((st.st_mode & S_IRWXO) != 0)
    throw EnvironmentError("the key file can be read by every user of the machine",
                           ErrorContext(file.string(), "", "", "key file"), "chmod 600 " + file.string());
  std::ifstream in(file);
  if (!in) key_file_failure(file, "cannot read the store's key file", errno);
  std::string line;
  std::vector<std::string> keys;
  bool magic = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line == kMagic) {
      magic = true;
    } else if (magic && is_hex(line, 64)) {
      keys.push_back(from_hex(line));
    } else {
      magic = false;
      break;
    }
  }
  if (!magic || keys.empty())
    throw InputError("not a cranio key file", ErrorContext(file.string(), "", "", "key file"),
                     "restore the store's key file from its backup, or set [privacy] key_file to it");
  return keys;
}

bool write_key_file(const fs::path& file, const std::vector<std::string>& keys, bool group, bool replace) {
  std::ostringstream text;
  text << "# cranio pseudonym key of an atlas store. Keep it private, apart from the store,\n"
          "# and backed up: without it no subject or study can be linked (docs/conventions.md).\n"
       << kMagic << "\n";
  for (const std::string& k : keys) text << hex_of(k) << "\n";
  const std::string bytes = text.str();
  const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  const mode_t mode = group ? (S_IRUSR | S_IWUSR | S_IRGRP) : (S_IRUSR | S_IWUSR);
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) key_file_failure(file, "cannot write the key file", errno);
  const bool written = ::fchmod(fd, mode) == 0 &&
                       ::write(fd, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()) &&
                       ::fsync(fd) == 0;
  const int e = errno;
  ::close(fd);
  if (!written) {
    ::unlink(tmp.c_str());
    key_file_failure(file, "cannot write the key file", e);
  }
  bool placed = true;
  if (replace) {
    if (::rename(tmp.c_str(), file.c_str()) != 0) key_file_failure(file, "cannot write the key file", errno);
  } else {
    placed = ::link(tmp.c_str(), file.c_str()) == 0;  // never replaces a key file made meanwhile
    const int le = errno;
    ::unlink(tmp.c_str());
    if (!placed && le != EEXIST) key_file_failure(file, "cannot write the key file", le);
  }
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return placed;
}

std::string new_random_key() {
  std::string key(32, '\0');
  std::size_t got = 0;
  while (got < key.size()) {
    const ssize_t n = ::getrandom(key.data() + got, key.size() - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw EnvironmentError(std::string("no random source: ") + std::strerror(errno), {}, "");
    got += static_cast<std::size_t>(n);
  }
  return key;
}

KeyRecord read_key_record(Catalog& c) {
  KeyRecord r;
  const std::string layers = meta_value(c, "key_layers");
  r.layers = layers.empty() ? 0 : std::stoi(layers);
  r.check = meta_value(c, "key_check");
  if (meta_value(c, "pseudonym_base") == "salted-sha256") r.legacy_salt = meta_value(c, "ledger_salt");
  return r;
}

void write_key_record(Catalog& c, const PseudonymKey& key) {
  set_meta(c, "pseudonym", "hmac-sha256");
  set_meta(c, "key_layers", std::to_string(key.keys.size()));
  set_meta(c, "key_check", key_check_value(key));
  if (!key.legacy_salt.empty()) set_meta(c, "pseudonym_base", "salted-sha256");
}

std::string key_check_value(const PseudonymKey& key) {
  return ledger_key(key, kCheckText);
}

std::string rehash_subject(const std::string& key, const std::string& stored) {
  return subject_form(hmac_sha256_hex(key, stored));
}

std::string rehash_ledger(const std::string& key, const std::string& stored) {
  return hmac_sha256_hex(key, stored);
}

bool is_subject_pseudonym(const std::string& stored) {
  return stored.rfind("S-", 0) == 0 && is_hex(stored.substr(2), 16);
}

}  // namespace atlas_detail

std::string key_file_path(const std::string& store, const PrivacyOptions& privacy) {
  if (!privacy.key_file.empty()) return privacy.key_file;
  // Beside the store's folder, named after it: "." and "a/" work too.
  std::error_code ec;
  fs::path folder = fs::absolute(store, ec).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();
  if (folder == folder.root_path()) return (folder / "cranio-store.key").string();
  const fs::path key = folder.parent_path() / (folder.filename().string() + ".key");
  return fs::path(store).is_absolute() ? key.string() : fs::relative(key, fs::current_path(ec), ec).string();
}

PseudonymKey store_key(const std::string& store, const PrivacyOptions& privacy) {
  atlas_detail::Catalog c(store, false, false);
  const atlas_detail::KeyRecord rec = atlas_detail::read_key_record(c);
  if (rec.layers == 0)
    throw InputError("the store's pseudonyms are unkeyed salted hashes, which anyone with a copy of the store can undo",
                     ErrorContext(store), "re-key it once with: cranio atlas rekey " + store);
  const std::string file = key_file_path(store, privacy);
  std::vector<std::string> keys = atlas_detail::read_key_file(file);
  if (static_cast<int>(keys.size()) < rec.layers)
    throw InputError("the key file is not this store's key (it holds fewer keys than the store uses)",
                     ErrorContext(file, "", "", "key file"), "set [privacy] key_file to the store's own key file");
  keys.resize(static_cast<std::size_t>(rec.layers));
  PseudonymKey k{std::move(keys), rec.legacy_salt};
  if (atlas_detail::key_check_value(k) != rec.check)
    throw InputError("the key file is not this store's key", ErrorContext(file, "", "", "key file"),
                     "set [privacy] key_file to the store's own key file");
  return k;
}

PseudonymKey plan_only_key() {
  return PseudonymKey{{sha256_bytes("cranio plan without a store")}, {}};
}

std::string ledger_key(const PseudonymKey& key, const std::string& text) {
  return atlas_detail::layered(key, text, atlas_detail::ledger_form);
}

std::string subject_key(const PseudonymKey& key, const std::string& subject) {
  return atlas_detail::layered(key, "subject\n" + subject, atlas_detail::subject_form);
}

}  // namespace cranio
