// The image reader module's search path and dlopen. The build passes in the module's file name,
// its path in the build tree and the installed library directory relative to the installed
// executables (librender/CMakeLists.txt).
#include "image_reader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

namespace lpe::render {

namespace {

std::vector<std::filesystem::path> candidates() {
    // An explicit choice replaces the search, for packagers and for the tests of this file.
    if (const char* chosen = std::getenv("LPE_IMAGE_READER"); chosen != nullptr && *chosen) {
        return {chosen};
    }
    std::vector<std::filesystem::path> paths;
    std::error_code ec;
    const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path dir = executable.parent_path();
        paths.push_back(dir / LPE_IMAGE_READER_NAME);
        paths.push_back(
            (dir / LPE_IMAGE_READER_INSTALL_DIR / LPE_IMAGE_READER_NAME).lexically_normal());
    }
    paths.emplace_back(LPE_IMAGE_READER_BUILD_PATH);
    return paths;
}

ImageReader load() {
    ImageReader reader;
    std::string tried;
    for (const std::filesystem::path& path : candidates()) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += (tried.empty() ? "" : ", ") + path.string();
            continue;
        }
        // Lazy binding, as the linked program had: resolving all of OpenImageIO's libraries'
        // symbols up front (RTLD_NOW) costs 80 M more instructions. Kept loaded for the life of
        // the process: OpenImageIO is not made to be unloaded.
        void* handle = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
        if (handle == nullptr) {
            const char* why = dlerror();
            reader.error = "cannot load the image reader " + path.string() + ": "
                           + (why != nullptr ? why : "unknown error");
            return reader;
        }
        void* symbol = dlsym(handle, LPE_READ_IMAGE_SYMBOL);
        if (symbol == nullptr) {
            reader.error = "the image reader " + path.string()
                           + " has no " LPE_READ_IMAGE_SYMBOL
                             " (it is from another version of lpe)";
            return reader;
        }
        reader.read = reinterpret_cast<LpeReadImage>(symbol);
        return reader;
    }
    reader.error = "image files are read by the module " LPE_IMAGE_READER_NAME
                   ", which was not found (looked for "
                   + tried + ")";
    return reader;
}

}  // namespace

const ImageReader& image_reader() {
    static const ImageReader reader = load();
    return reader;
}

}  // namespace lpe::render
