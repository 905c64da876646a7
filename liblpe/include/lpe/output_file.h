// Outputs are written beside their target under a temporary name, then renamed over it, so that
// a failed write leaves an earlier file intact. This says where, and refuses targets a rename
// would destroy.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace lpe {

/// Why `path` cannot be an output, or nothing when it can. An existing path that is not a
/// regular file (a device such as /dev/null, a directory, a pipe) would be replaced by the
/// rename: run as root, `-o /dev/null` would otherwise swap the device for a file.
std::optional<std::string> output_path_problem(const std::string& path);

/// The temporary name beside `path`: hidden, with this process's id (two runs writing the same
/// output must not share one) and `suffix` (writers that pick a format by extension need it).
std::filesystem::path temporary_output_path(const std::string& path, const std::string& suffix);

/// Renames the finished `temporary` over `path`. On failure the temporary is removed and the
/// reason returned ("cannot rename the finished file into place: ..."); nothing on success.
std::optional<std::string> move_into_place(const std::filesystem::path& temporary,
                                           const std::string& path);

}  // namespace lpe
