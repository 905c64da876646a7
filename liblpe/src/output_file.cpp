// Temporary names and target checks for outputs written by rename.
#include "lpe/output_file.h"

#include <unistd.h>

namespace lpe {

std::optional<std::string> output_path_problem(const std::string& path) {
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) {
        return std::nullopt;
    }
    return std::filesystem::is_directory(status)
               ? "is a folder, not a file"
               : "exists and is not a regular file (a device or a pipe): refusing to replace it";
}

std::filesystem::path temporary_output_path(const std::string& path, const std::string& suffix) {
    const std::filesystem::path target(path);
    return target.parent_path()
           / ("." + target.filename().string() + "." + std::to_string(::getpid()) + suffix);
}

std::optional<std::string> move_into_place(const std::filesystem::path& temporary,
                                           const std::string& path) {
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (!ec) {
        return std::nullopt;
    }
    const std::string why = ec.message();
    std::filesystem::remove(temporary, ec);
    return "cannot rename the finished file into place: " + why;
}

}  // namespace lpe
