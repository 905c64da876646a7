// load_gltf(): reading a .gltf or .glb with tinygltf, then converting it step by step, every
// problem a diagnostic and nothing thrown out.
#include "render/gltf_loader.h"

#include "gltf_context.h"

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <new>
#include <sstream>

namespace lpe::render {

namespace {

/// tinygltf's image callback. Image files are left for OpenImageIO, which reads more formats
/// than stb (EXR, HDR); embedded images keep their encoded bytes (`as_is`) and are decoded
/// only if a material uses them. `user_data` is the model being loaded.
bool keep_image_bytes(tinygltf::Image* image,
                      int index,
                      std::string* err,
                      std::string* /*warn*/,
                      int /*width*/,
                      int /*height*/,
                      const unsigned char* bytes,
                      int size,
                      void* user_data) {
    if (!image->uri.empty()) {
        return true;
    }
    const std::string where = gltf::item_path("images", static_cast<std::size_t>(index));
    // tinygltf checks that an image's bufferView and buffer exist, but not that the view's
    // bytes lie inside the buffer: check before reading them.
    const auto* model = static_cast<const tinygltf::Model*>(user_data);
    if (image->bufferView >= 0) {
        const tinygltf::BufferView& view =
            model->bufferViews[static_cast<std::size_t>(image->bufferView)];
        const std::size_t buffer_size =
            model->buffers[static_cast<std::size_t>(view.buffer)].data.size();
        if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset) {
            *err += where + ": bufferViews[" + std::to_string(image->bufferView)
                    + "] runs past the end of its buffer\n";
            return false;
        }
    }
    if (bytes == nullptr || size <= 0) {
        *err += where + ": the image is empty\n";
        return false;
    }
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

/// The length of the valid UTF-8 sequence starting at `i`, or 0.
std::size_t utf8_length(const std::string& s, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = byte(i);
    const std::size_t n = c >= 0xF0 && c <= 0xF4  ? 4
                          : c >= 0xE0             ? 3
                          : c >= 0xC2 && c < 0xE0 ? 2
                                                  : 0;
    if (n == 0 || i + n > s.size()) {
        return 0;
    }
    for (std::size_t k = 1; k < n; ++k) {
        if ((byte(i + k) & 0xC0) != 0x80) {
            return 0;
        }
    }
    return n;
}

/// tinygltf's JSON errors quote the bytes around the failure, which in a damaged file can be
/// anything: escape control characters and invalid UTF-8 so that a message stays printable.
std::string printable(const std::string& text) {
    static const char* kHex = "0123456789abcdef";
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += text[i++];
        } else if (const std::size_t n = c >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
            out.append(text, i, n);
            i += n;
        } else {
            out += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
            ++i;
        }
    }
    return out;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty()) {
            lines.push_back(printable(line));
        }
    }
    return lines;
}

Diagnostic make_diagnostic(Severity severity,
                           std::string message,
                           std::vector<std::string> notes = {}) {
    Diagnostic d;
    d.severity = severity;
    d.kind = ErrorKind::SyntaxError;
    d.message = std::move(message);
    d.notes = std::move(notes);
    return d;
}

/// The outcome of tinygltf's parse, its messages turned into our diagnostics.
struct Parsed {
    bool ok = false;
    std::vector<Diagnostic> errors;
    std::vector<Diagnostic> warnings;
};

Parsed parse_file(const std::string& path, bool binary, tinygltf::Model& model) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keep_image_bytes, &model);
    std::string err, warn;
    Parsed parsed;
    parsed.ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                       : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    for (const std::string& line : lines_of(warn)) {
        // Image files are read (and a missing one reported) by the loader itself, and only if
        // a material uses them; tinygltf's own attempt would say it twice.
        if (line.rfind("File not found : ", 0) == 0
            || line.rfind("Failed to load external 'uri' for image[", 0) == 0) {
            continue;
        }
        parsed.warnings.push_back(make_diagnostic(Severity::Warning, path + ": " + line));
    }
    std::vector<std::string> err_lines = lines_of(err);
    if (!parsed.ok) {
        const std::string first = err_lines.empty() ? "tinygltf gave no reason" : err_lines[0];
        std::vector<std::string> notes(err_lines.begin() + (err_lines.empty() ? 0 : 1),
                                       err_lines.end());
        parsed.errors.push_back(make_diagnostic(
            Severity::Error,
            path + ": not a valid glTF " + (binary ? "binary" : "file") + ": " + first,
            std::move(notes)));
    } else {
        // tinygltf also reports problems it recovered from as errors.
        for (const std::string& line : err_lines) {
            parsed.warnings.push_back(make_diagnostic(Severity::Warning, path + ": " + line));
        }
    }
    return parsed;
}

/// The checks that need no parsing: the file type by extension, and that the file is there.
bool check_file(const std::string& path, bool& binary, std::vector<Diagnostic>& errors) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".gltf" && extension != ".glb") {
        errors.push_back(
            make_diagnostic(Severity::Error, path + ": not a glTF file (expected .gltf or .glb)"));
        return false;
    }
    binary = extension == ".glb";
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) {
        errors.push_back(
            make_diagnostic(Severity::Error, path + ": cannot open the file: it does not exist"));
        return false;
    }
    if (std::filesystem::is_directory(status)) {
        errors.push_back(
            make_diagnostic(Severity::Error, path + ": cannot open the file: it is a directory"));
        return false;
    }
    return true;
}

void convert(gltf::LoadContext& ctx, const LoadOptions& options) {
    gltf::check_extensions_and_features(ctx);
    if (ctx.diagnostics.has_errors()) {
        // A required extension changes what the rest of the file means: stop here.
        return;
    }
    gltf::check_misplaced_lpe_keys(ctx);
    gltf::convert_materials(ctx);
    const gltf::SceneGraph graph = gltf::traverse_scene(ctx);
    gltf::flatten_meshes(ctx, graph.meshes);
    gltf::place_lights(ctx, graph.lights);
    gltf::choose_camera(ctx, graph.cameras, options, graph.scene);
    gltf::read_environment(ctx, graph.scene);
    gltf::check_label_collisions(ctx);
    if (ctx.scene.meshes.empty() && !ctx.diagnostics.has_errors()) {
        ctx.warn("", "the scene has no triangle meshes");
    }
}

Expected<Scene> load_unchecked(const std::string& path, const LoadOptions& options) {
    bool binary = false;
    std::vector<Diagnostic> errors;
    if (!check_file(path, binary, errors)) {
        return errors;
    }
    tinygltf::Model model;
    Parsed parsed = parse_file(path, binary, model);
    if (!parsed.ok) {
        Expected<Scene> result(std::move(parsed.errors));
        result.warnings() = std::move(parsed.warnings);
        return result;
    }

    gltf::LoadContext ctx(path, model);
    convert(ctx, options);
    std::vector<Diagnostic> warnings = std::move(parsed.warnings);
    for (Diagnostic& d : ctx.diagnostics.take_warnings()) {
        warnings.push_back(std::move(d));
    }
    Expected<Scene> result = ctx.diagnostics.has_errors()
                                 ? Expected<Scene>(ctx.diagnostics.take_errors())
                                 : Expected<Scene>(std::move(ctx.scene));
    result.warnings() = std::move(warnings);
    return result;
}

}  // namespace

Expected<Scene> load_gltf(const std::string& path, const LoadOptions& options) {
    // tinygltf, OpenImageIO and the standard library may throw (std::bad_alloc above all);
    // nothing crosses this boundary.
    try {
        return load_unchecked(path, options);
    } catch (const std::bad_alloc&) {
        return make_diagnostic(Severity::Error, path + ": out of memory while loading the scene");
    } catch (const std::exception& e) {
        return make_diagnostic(Severity::Error, path + ": " + e.what());
    } catch (...) {
        return make_diagnostic(Severity::Error, path + ": unknown error while loading the scene");
    }
}

}  // namespace lpe::render
