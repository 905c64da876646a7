// lpe-comp presets: the preset names, expressions and descriptions.
#include "commands.h"
#include "report.h"

#include "lpe/presets.h"

#include <iomanip>
#include <iostream>

namespace lpe::app {

void add_presets_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    CLI::App* sub =
        app.add_subcommand("presets", "List the preset AOVs (V-Ray's documented expressions)");
    sub->callback([&options, &exit_code] {
        if (options.json) {
            std::cout << "[";
            bool first = true;
            for (const Preset& p : presets()) {
                std::cout << (first ? "\n" : ",\n") << "  {\"name\": " << json_string(p.name)
                          << ", \"expression\": " << json_string(p.expression)
                          << ", \"description\": " << json_string(p.description) << "}";
                first = false;
            }
            std::cout << "\n]\n";
        } else {
            std::size_t name_width = 0;
            std::size_t expression_width = 0;
            for (const Preset& p : presets()) {
                name_width = std::max(name_width, p.name.size());
                expression_width = std::max(expression_width, p.expression.size());
            }
            for (const Preset& p : presets()) {
                std::cout << std::left << std::setw(int(name_width) + 2) << p.name
                          << std::setw(int(expression_width) + 2) << p.expression << p.description
                          << "\n";
            }
        }
        exit_code = kExitSuccess;
    });
}

}  // namespace lpe::app
