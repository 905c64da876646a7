// --aov and --preset as one list, in the order they were typed. CLI11 collects each option's
// values on its own, which put every --aov before every --preset whatever the command line
// said, and the layers' order is the EXR's (and Nuke's Shuffle menu's) order.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace lpe::app {

struct LayerFlag {
    bool preset = false;  ///< from --preset (a preset name), else from --aov
    std::string value;    ///< NAME=EXPR or a preset name
};

/// Adds repeatable --aov and --preset options to `app`; each value is appended to `out` as it
/// is parsed, so `out` keeps the command line's order.
void add_layer_flags(CLI::App& app,
                     std::vector<LayerFlag>& out,
                     const std::string& aov_help,
                     const std::string& preset_help);

/// The flags' values, every kind in order.
std::vector<std::string> layer_flag_values(const std::vector<LayerFlag>& flags);

}  // namespace lpe::app
