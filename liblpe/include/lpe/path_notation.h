// The debug notation for paths, used by `lpe-comp match`, reports and tests:
//
//   C R:D:o=floor:m=wood T:S R:G:m=car:lobe=coat L:o=key
//
// Vertices are separated by spaces: EVENT[:SCATTER]{:o=NAME|:m=NAME|:lobe=NAME|:delta}.
// SCATTER (D G S s) is required on R and T and refused elsewhere; o= is the object label (a
// light's label on L), m= the material label, lobe= coat or sheen; :delta marks a point, spot
// or directional light (L only; invisible to expressions). Each field appears at most once.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/diagnostic.h"
#include "lpe/path_key.h"

#include <optional>
#include <string>
#include <string_view>

namespace lpe {

/// Parses one vertex ("R:D:o=floor").
Expected<Vertex> parse_vertex(std::string_view text);
/// Parses a whole path and checks that it is well formed (C, R/T/V..., one L/O/B).
Expected<Path> parse_path(std::string_view text);

std::string format_vertex(const Vertex& vertex);
std::string format_path(const Path& path);

/// A path log's key in the same notation: an exact key as its path ("C R:D L:o=key"); a key
/// with an order-free middle as "C R:D (3 vertices among R:D, T:S) R:D L:o=key", the prefix and
/// the last vertex exact, then the emitter.
std::string format_key(const PathKey& key, const VertexKindTable& kinds);
/// The key with prefix length `k` that a well-formed path is logged under; nullopt when one of
/// its vertices is not in `kinds` (no entry of a log with those kinds holds the path).
std::optional<PathKey> key_of_path(const Path& path, const VertexKindTable& kinds, int k);

}  // namespace lpe
