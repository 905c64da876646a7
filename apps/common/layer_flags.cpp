// --aov and --preset in command-line order.
#include "layer_flags.h"

namespace lpe::app {

void add_layer_flags(CLI::App& app,
                     std::vector<LayerFlag>& out,
                     const std::string& aov_help,
                     const std::string& preset_help) {
    // trigger_on_parse runs the function at each occurrence, with that occurrence's values.
    auto appender = [&out](bool preset) {
        return [&out, preset](const std::vector<std::string>& values) {
            for (const std::string& v : values) {
                out.push_back({preset, v});
            }
        };
    };
    app.add_option_function<std::vector<std::string>>("--aov", appender(false), aov_help)
        ->trigger_on_parse();
    app.add_option_function<std::vector<std::string>>("--preset", appender(true), preset_help)
        ->trigger_on_parse();
}

std::vector<std::string> layer_flag_values(const std::vector<LayerFlag>& flags) {
    std::vector<std::string> values;
    for (const LayerFlag& f : flags) {
        values.push_back(f.value);
    }
    return values;
}

}  // namespace lpe::app
