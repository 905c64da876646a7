// Finding and opening the image reader module (OpenImageIO behind dlopen) the first time an
// image file is read, so that renders without image files never load OpenImageIO.
#pragma once

#include "image_reader_abi.h"

#include <string>

namespace lpe::render {

/// The module's read function, or why it could not be loaded.
struct ImageReader {
    LpeReadImage read = nullptr;
    std::string error;  ///< set when `read` is null: which files were tried and what failed
};

/// Opens the module once per process (thread-safe) and keeps it loaded. It is looked for next
/// to the executable, in the installed library directory relative to it, and in the build tree
/// it was built in, which tests and benchmarks linking librender rely on. The environment
/// variable LPE_IMAGE_READER, if set, names the only file tried.
const ImageReader& image_reader();

}  // namespace lpe::render
