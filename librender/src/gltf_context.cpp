// The glTF loader's diagnostics sink and its readers for tinygltf::Value trees.
#include "gltf_context.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace lpe::render::gltf {

std::string item_path(std::string_view array, std::size_t index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

// --- DiagnosticSink ----------------------------------------------------------------------

std::string DiagnosticSink::message(const std::string& where, const std::string& what) const {
    return where.empty() ? m_file + ": " + what : m_file + ": " + where + ": " + what;
}

void DiagnosticSink::error(const std::string& where,
                           const std::string& what,
                           std::vector<std::string> notes,
                           ErrorKind kind) {
    Diagnostic d;
    d.severity = Severity::Error;
    d.kind = kind;
    d.message = message(where, what);
    d.notes = std::move(notes);
    m_errors.push_back(std::move(d));
}

void DiagnosticSink::warn(const std::string& where, const std::string& what) {
    Diagnostic d;
    d.severity = Severity::Warning;
    d.kind = ErrorKind::SyntaxError;
    d.message = message(where, what);
    m_warnings.push_back(std::move(d));
}

void DiagnosticSink::warn_once(const std::string& key,
                               const std::string& where,
                               const std::string& what) {
    const auto it = m_once.find(key);
    if (it != m_once.end()) {
        ++it->second.second;
        return;
    }
    m_once.emplace(key, std::make_pair(m_warnings.size(), std::size_t{0}));
    warn(where, what);
}

std::vector<Diagnostic> DiagnosticSink::take_warnings() {
    for (const auto& [key, place] : m_once) {
        const auto [index, repeats] = place;
        if (repeats > 0) {
            m_warnings[index].notes.push_back("and in " + std::to_string(repeats) + " more place"
                                              + (repeats == 1 ? "" : "s"));
        }
    }
    m_once.clear();
    return std::move(m_warnings);
}

LoadContext::LoadContext(const std::string& file_path, const tinygltf::Model& gltf_model)
    : file(file_path),
      base_dir(std::filesystem::path(file_path).parent_path().string()),
      model(gltf_model),
      diagnostics(file_path) {
    scene.source = file_path;
}

// --- Values ------------------------------------------------------------------------------

const tinygltf::Value* find_member(const tinygltf::Value& object, const std::string& key) {
    if (!object.IsObject() || !object.Has(key)) {
        return nullptr;
    }
    return &object.Get(key);
}

namespace {

/// Converts a JSON number to float, or reports it (only absurd magnitudes fail).
bool to_float(LoadContext& ctx,
              const tinygltf::Value& value,
              const std::string& where,
              float& out) {
    const double d = value.GetNumberAsDouble();
    if (!std::isfinite(d) || std::fabs(d) > std::numeric_limits<float>::max()) {
        ctx.error(where, "the number " + std::to_string(d) + " is out of range");
        return false;
    }
    out = static_cast<float>(d);
    return true;
}

std::string number_text(float v) {
    std::string text = std::to_string(v);
    // std::to_string prints six decimals; drop the trailing zeros for a readable message.
    while (text.size() > 1 && text.back() == '0') {
        text.pop_back();
    }
    if (!text.empty() && text.back() == '.') {
        text.pop_back();
    }
    return text;
}

void clamp_with_warning(LoadContext& ctx, const std::string& where, float& v, float lo, float hi) {
    if (v < lo || v > hi) {
        const float clamped = std::clamp(v, lo, hi);
        ctx.warn(where, number_text(v) + " is outside [" + number_text(lo) + ", "
                            + (hi > 1e38f ? std::string("inf") : number_text(hi)) + "]; using "
                            + number_text(clamped));
        v = clamped;
    }
}

}  // namespace

float clamp_number(LoadContext& ctx, double value, const std::string& where, float lo, float hi) {
    float v = static_cast<float>(std::clamp(value, -3.4e38, 3.4e38));
    clamp_with_warning(ctx, where, v, lo, hi);
    return v;
}

bool read_number(LoadContext& ctx,
                 const tinygltf::Value& object,
                 const std::string& key,
                 const std::string& where,
                 float& out,
                 float lo,
                 float hi) {
    const tinygltf::Value* value = find_member(object, key);
    if (value == nullptr) {
        return true;
    }
    const std::string path = where + "." + key;
    if (!value->IsNumber()) {
        ctx.error(path, "expected a number");
        return false;
    }
    float v = 0;
    if (!to_float(ctx, *value, path, v)) {
        return false;
    }
    clamp_with_warning(ctx, path, v, lo, hi);
    out = v;
    return true;
}

bool read_rgb(LoadContext& ctx,
              const tinygltf::Value& object,
              const std::string& key,
              const std::string& where,
              Rgb& out,
              float lo,
              float hi) {
    const tinygltf::Value* value = find_member(object, key);
    if (value == nullptr) {
        return true;
    }
    const std::string path = where + "." + key;
    if (!value->IsArray() || value->ArrayLen() != 3) {
        ctx.error(path, "expected an array of 3 numbers");
        return false;
    }
    float rgb[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
        const tinygltf::Value& component = value->Get(i);
        if (!component.IsNumber()) {
            ctx.error(path, "expected an array of 3 numbers");
            return false;
        }
        if (!to_float(ctx, component, path, rgb[i])) {
            return false;
        }
        clamp_with_warning(ctx, item_path(path, static_cast<std::size_t>(i)), rgb[i], lo, hi);
    }
    out = Rgb(rgb[0], rgb[1], rgb[2]);
    return true;
}

namespace {

/// Where a known key is read, for a note when one is put somewhere else.
std::string where_read(const std::string& key) {
    if (key == "lpe_label") {
        return "lpe_label is read from nodes (in Blender, Object custom properties) and materials";
    }
    if (key == "lpe_light") {
        return "lpe_light is read from materials";
    }
    if (key == "lpe_environment") {
        return "lpe_environment is read from the scene's extras, the file's or the asset's";
    }
    return "";
}

}  // namespace

void check_lpe_keys(LoadContext& ctx,
                    const tinygltf::Value& extras,
                    const std::string& where,
                    const std::vector<std::string>& accepted) {
    for (const std::string& key : extras.Keys()) {
        if (key.rfind("lpe_", 0) != 0
            || std::find(accepted.begin(), accepted.end(), key) != accepted.end()) {
            continue;
        }
        if (const std::string note = where_read(key); !note.empty()) {
            ctx.error(where, "'" + key + "' is not read here", {note}, ErrorKind::UnknownName);
            continue;
        }
        std::string what = "unknown key '" + key + "'";
        if (!accepted.empty()) {
            what += " (accepted here: ";
            for (std::size_t i = 0; i < accepted.size(); ++i) {
                what += (i ? ", " : "") + accepted[i];
            }
            what += ")";
        }
        ctx.error(where, what, did_you_mean(key, accepted), ErrorKind::UnknownName);
    }
}

// --- Names -------------------------------------------------------------------------------

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) {
        row[j] = j;
    }
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

}  // namespace

std::string closest_name(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_distance = std::numeric_limits<std::size_t>::max();
    for (const std::string& candidate : candidates) {
        const std::size_t d = edit_distance(name, candidate);
        if (d < best_distance) {
            best = candidate;
            best_distance = d;
        }
    }
    // More than a third of the letters changed is a different name, not a typo.
    const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
    return best_distance <= limit ? best : std::string();
}

std::vector<std::string> did_you_mean(const std::string& name,
                                      const std::vector<std::string>& candidates) {
    const std::string best = closest_name(name, candidates);
    if (best.empty()) {
        return {};
    }
    return {"did you mean '" + best + "'?"};
}

}  // namespace lpe::render::gltf
