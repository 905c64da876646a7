// The payloads of a log's INFO, KIND and KEYS sections (docs/pathlog.md 3.4-3.6), the same in
// versions 1 and 2 but for INFO's format_version. Private to liblpe.
#pragma once

#include "lpe/path_log.h"

#include <string>
#include <string_view>

namespace lpe::log_io {

std::string info_payload(const PathLogInfo& info, int version);
/// What a log of this version without a roulette_start field means (docs/pathlog.md 3.4).
int roulette_start_when_unstated(int version, int max_depth);
std::string kind_payload(const PathLogInfo& info);
std::string key_payload(const std::vector<PathKey>& keys);

/// Each parser checks its payload completely and fills its part of `log`; false with `error`.
bool parse_info(const std::string& path,
                std::string_view raw,
                int version,
                PathLogInfo& info,
                long long& camera_kind,
                Diagnostic& error);
/// Needs INFO's camera_kind as read (parse_kinds checks that it names a camera kind).
bool parse_kinds(const std::string& path,
                 std::string_view raw,
                 long long camera_kind,
                 PathLogInfo& info,
                 Diagnostic& error);
bool parse_keys(const std::string& path,
                std::string_view raw,
                const PathLogInfo& info,
                std::vector<PathKey>& keys,
                Diagnostic& error);

}  // namespace lpe::log_io
