// Durable writes: a finished file, or a rename inside a folder, survives a
// power loss only once it is fsynced (docs/reliability.md, "A durable
// store"). Each step of a durable update is also a numbered crash point, so
// that a test can end the process right after any of them.
#pragma once

#include <filesystem>

namespace cranio {

// fsync of a file's data, or of a folder's entries (renames, new names).
// Throws EnvironmentError (disk, permissions) naming the path.
void sync_file(const std::filesystem::path& file);
void sync_folder(const std::filesystem::path& folder);

// Marks that one step of a durable update is done. When the process's crash
// point is this step's number (1-based, counted over the process), the
// process ends at once with exit code kCrashPointExitCode, as a power loss
// would: no destructor runs and no transaction is rolled back.
void crash_point();

// Test hook, set once by the app at start (CRANIO_TEST_CRASH_AT); 0: off.
void set_crash_point(int step);
inline constexpr int kCrashPointExitCode = 86;

}  // namespace cranio
