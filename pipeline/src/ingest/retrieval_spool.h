// The spool of one PACS ingest run (docs/reliability.md, "PACS spool").
#pragma once

#include <filesystem>
#include <string>

namespace cranio {

// STORE/spool/run-<pid>: made with the store's access (0700), and locked
// (flock) while its run lives. The destructor removes it, also when the run
// ends by an error; a folder that a killed run left is unlocked, and the
// next run's constructor removes it.
class RetrievalSpool {
 public:
  explicit RetrievalSpool(const std::string& store);
  ~RetrievalSpool();
  RetrievalSpool(const RetrievalSpool&) = delete;
  RetrievalSpool& operator=(const RetrievalSpool&) = delete;
  // A study's retrieval folder (not made: the retrieval makes it).
  [[nodiscard]] std::filesystem::path study_folder(const std::string& key) const;

 private:
  std::filesystem::path root_, dir_;
  int lock_fd_ = -1;
};

}  // namespace cranio
