// The C interface between librender and the image reader module (image_reader/), which reads
// image files with OpenImageIO. A C interface, versioned in the symbol's name, so that a module
// from another build fails to load with a clear message instead of misbehaving.
#pragma once

#include <cstddef>

extern "C" {

/// What the file holds, as the module found it.
struct LpeImageLayout {
    int width;
    int height;
    int channels;       ///< in the file; the module reads the first min(channels, 4)
    int alpha_channel;  ///< the file's alpha channel, or -1
    int is_float;       ///< floating-point values (linear whatever the encoding)
    int is_8bit;        ///< 8-bit unsigned values, so that k / 255 is exact
};

/// Where the module should store the interleaved float values of the first min(channels, 4)
/// channels, rows top to bottom; null refuses the image (the caller explains why).
typedef float* (*LpeImageDestination)(void* context, const LpeImageLayout* layout);

enum LpeReadImageStatus { kLpeImageRead = 0, kLpeImageFailed = 1, kLpeImageRefused = 2 };

/// Reads subimage 0, mip level 0 of `path`, colour and alpha unassociated. On kLpeImageFailed
/// `error` holds the reason (nul-terminated, cut to `error_size`). Never throws.
typedef int (*LpeReadImage)(const char* path,
                            LpeImageDestination destination,
                            void* context,
                            char* error,
                            std::size_t error_size);

}  // extern "C"

/// The name the module exports its LpeReadImage under.
#define LPE_READ_IMAGE_SYMBOL "lpe_read_image_v1"
