// lpe-comp run COMP.toml: the whole comp in one go — layers from a path log (or taken by name
// from a layers EXR), each converted into the working space and graded, recombined into
// comp.exr, written with previews and a contact sheet, and checked back to the beauty.
//
// Everything is computed before anything is written, and every file is written to a temporary
// name and renamed: bad input leaves earlier outputs as they were.
#include "commands.h"
#include "energy_notes.h"
#include "layer_flags.h"
#include "report.h"

#include "comp/checks.h"
#include "comp/colour.h"
#include "comp/comp_file.h"
#include "comp/layers_exr.h"
#include "comp/pictures.h"
#include "comp/recombine.h"
#include "lpe/log_precision.h"
#include "lpe/output_file.h"
#include "lpe/path_log.h"
#include "lpe/path_notation.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace lpe::app {

namespace {

namespace fs = std::filesystem;

struct RunArgs {
    std::string comp_file;
    // A comp without a file: the same settings as flags.
    std::vector<LayerFlag> layers;  ///< --aov and --preset, in command-line order
    std::vector<std::string> grades;
    std::string aov_file;
    bool remainder = false, require_exact = false, half = false;
    std::string log, exr, output_directory, ocio;
    bool no_pictures = false;
};

// The renderer's working space; a log is always in it.
constexpr const char* kRendererSpace = "Linear Rec.709 (sRGB)";

// One layer as the run carries it: the comp file's entry, its image before and after grading.
struct RunLayer {
    comp::CompLayer spec;
    std::string expression;  ///< its source, for headers and the contact sheet
    comp::RgbImage image;    ///< in the working space, ungraded
    comp::RgbImage graded;
    std::optional<LogAov> certified;  ///< from a log: exactness and totals (image moved to `image`)
};

// Reads the input into the beauty, alpha and the layers' images, in the input's own space.
struct Input {
    comp::LayersImage image;         ///< beauty, alpha, frame
    std::optional<PathLog> log;      ///< when the input is a log
    std::string colour_space;        ///< what the pixels are in
    std::vector<std::string> notes;  ///< for the report
};

// Throws nothing; prints its errors. The layers' images are filled in `layers`.
std::optional<Input> read_input(const comp::CompSpec& spec,
                                const std::string& comp_text,
                                std::vector<RunLayer>& layers,
                                const GlobalOptions& options) {
    Input input;
    if (!spec.log.empty()) {
        Expected<PathLog> log = read_path_log_shown(spec.log, options.progress);
        if (!log) {
            print_diagnostics("", "", log.errors());
            return std::nullopt;
        }
        input.log = std::move(log).value();
        const PathLogInfo& info = input.log->info;
        input.image.frame = comp::log_frame(info);
        input.image.beauty = comp::log_image(info, log_beauty(*input.log));
        const float n = float(std::max(info.samples(), 1));
        for (float a : input.log->alpha) {
            input.image.alpha.push_back(a / n);
        }
        input.image.samples = info.samples();
        input.image.attributes = {"lpe:scene=" + info.scene};
        if (info.mantissa_bits < kFullMantissaBits) {
            input.notes.push_back(
                "the log's values are " + describe_log_precision(info.mantissa_bits)
                + "; certification is about which paths a layer takes, and the check sums the "
                  "same rounded entries, so only the pixels carry the rounding");
        }
        input.colour_space =
            spec.input_colour_space.empty() ? kRendererSpace : spec.input_colour_space;
        // Every layer compiled, then all evaluated in one pass over the log.
        std::vector<CompiledExpression> compiled;
        compiled.reserve(layers.size());
        for (const RunLayer& layer : layers) {
            Expected<CompiledExpression> c = CompiledExpression::compile(
                *layer.spec.expression, state_limit(options.max_states));
            if (!c) {
                print_diagnostics(spec.path + ": layer '" + layer.spec.name + "'", layer.expression,
                                  c.errors());
                return std::nullopt;
            }
            compiled.push_back(std::move(c).value());
        }
        std::vector<const CompiledExpression*> pointers;
        for (const CompiledExpression& c : compiled) {
            pointers.push_back(&c);
        }
        std::vector<LogAov> certified = evaluate_log_shown(*input.log, pointers, options.progress);
        for (std::size_t i = 0; i < layers.size(); ++i) {
            layers[i].image = comp::log_image(info, certified[i].image);
            certified[i].image = {};  // the report needs its totals only
            layers[i].certified = std::move(certified[i]);
        }
        (void)comp_text;
        return input;
    }
    Expected<comp::LayersImage> exr = comp::read_layers_exr(spec.exr);
    if (!exr) {
        print_diagnostics("", "", exr.errors());
        return std::nullopt;
    }
    input.image = std::move(exr).value();
    for (RunLayer& layer : layers) {
        const comp::ExrLayer* found = input.image.find(layer.spec.name);
        if (!found) {
            std::string names;
            for (const comp::ExrLayer& l : input.image.layers) {
                names += (names.empty() ? "" : ", ") + l.name;
            }
            std::cerr << program_name() << ": error: " << spec.exr << ": has no layer '"
                      << layer.spec.name
                      << "'; its layers are: " << (names.empty() ? "(none)" : names) << "\n";
            return std::nullopt;
        }
        if (layer.spec.expression && !found->expression.empty()
            && layer.spec.expression->source != found->expression) {
            std::cerr << program_name() << ": error: " << spec.path << ": layer '"
                      << layer.spec.name << "' says " << layer.spec.expression->source << " but "
                      << spec.exr << " holds " << found->expression
                      << "; an EXR's layers are taken as they are, by name\n";
            return std::nullopt;
        }
        layer.image = found->image;
        if (layer.expression.empty()) {
            layer.expression = found->expression;
        }
    }
    input.colour_space = spec.input_colour_space;
    if (input.colour_space.empty()) {
        input.colour_space = input.image.colour_space;
    }
    const comp::Frame& frame = input.image.frame;
    if (frame.x0 != frame.full_x0 || frame.y0 != frame.full_y0
        || input.image.beauty.width != frame.full_width
        || input.image.beauty.height != frame.full_height) {
        auto box = [](int x0, int y0, int w, int h) {
            return "(" + std::to_string(x0) + ", " + std::to_string(y0) + ") to ("
                   + std::to_string(x0 + w - 1) + ", " + std::to_string(y0 + h - 1) + ")";
        };
        input.notes.push_back(
            "the data window "
            + box(frame.x0, frame.y0, input.image.beauty.width, input.image.beauty.height)
            + " is not the display window "
            + box(frame.full_x0, frame.full_y0, frame.full_width, frame.full_height)
            + ": the EXRs keep both, the previews show the display window");
    }
    if (!input.image.skipped.empty()) {
        std::string list;
        for (const std::string& s : input.image.skipped) {
            list += (list.empty() ? "" : ", ") + s;
        }
        input.notes.push_back("channels that are not RGB layers, left out: " + list);
    }
    return input;
}

// The input's colour space as the config names it. An EXR without lpe's tag is named by its
// primaries (comp/src/layers_exr.cpp): "Linear" for Rec.709 (the renderer's space), ACEScg or
// ACES2065-1; other primaries give no name.
std::optional<std::string> resolve_colour_space(const std::string& tagged,
                                                const comp::ColourConfig& colour,
                                                std::vector<std::string>& notes) {
    if (tagged.empty()) {
        notes.push_back(
            "the input names no colour space lpe recognises (no lpe:colorspace, and "
            "primaries other than Rec.709 or ACES): taken as "
            + colour.working_space() + " (set [input] colorspace to say otherwise)");
        return colour.working_space();
    }
    if (colour.has_colour_space(tagged)) {
        return tagged;
    }
    for (const char* alias : {"lin_rec709", "Linear", "linear", "scene_linear"}) {
        if (tagged == alias && colour.has_colour_space(kRendererSpace)) {
            return std::string(kRendererSpace);
        }
    }
    std::cerr << program_name() << ": error: the input is tagged '" << tagged
              << "', which the OCIO config (" << colour.source()
              << ") does not know; set [input] colorspace to one of its colour spaces\n";
    return std::nullopt;
}

struct Outcome {
    std::ostringstream report;        ///< for people: the terminal and the report file
    std::vector<std::string> layers;  ///< for --json: one object per layer
    std::vector<std::string> checks;  ///< for --json: one object per check
    bool passed = true;
};

std::string json_number(double v) {
    std::ostringstream out;
    out << std::setprecision(9) << v;
    return out.str();
}

// The symbolic and numeric check of a partition over the log; appends to the report.
bool check_over_log(const PathLog& log,
                    const std::string& title,
                    const std::vector<NamedExpression>& parts,
                    const Expression& whole,
                    double tolerance,
                    std::size_t max_states,
                    Outcome& outcome) {
    std::ostream& report = outcome.report;
    Expected<PartitionReport> symbolic =
        check_partition(parts, whole, log.info.kinds, 3, max_states);
    if (!symbolic) {
        print_diagnostics(title, "", symbolic.errors());
        return false;
    }
    std::vector<CompiledExpression> compiled;
    for (const NamedExpression& part : parts) {
        Expected<CompiledExpression> c = CompiledExpression::compile(part.expression, max_states);
        if (!c) {
            print_diagnostics(title + ": " + part.name, part.expression.source, c.errors());
            return false;
        }
        compiled.push_back(std::move(c).value());
    }
    Expected<CompiledExpression> universe = CompiledExpression::compile(whole, max_states);
    if (!universe) {
        print_diagnostics(title, whole.source, universe.errors());
        return false;
    }
    const comp::EnergyReport energy = comp::energy_report(log, compiled, *universe);
    const bool numeric = energy.sum.within(tolerance) && energy.ambiguous == 0;
    const bool ok = symbolic->partitions() && numeric;
    report << (ok ? "  ok      " : "  FAILED  ") << title << "\n";
    std::string names;
    for (const NamedExpression& part : parts) {
        names += (names.empty() ? "" : " + ") + part.name;
    }
    report << "          " << names << " = " << whole.source << "\n";
    for (const auto& o : symbolic->overlaps) {
        report << "          overlap: `" << format_path(o.witness) << "` is in both "
               << parts[o.first].name << " and " << parts[o.second].name
               << overlap_energy_note(energy, o.first, o.second) << "\n";
    }
    for (const Path& gap : symbolic->gaps) {
        report << "          gap: `" << format_path(gap) << "` is in no layer"
               << gap_energy_note(energy, log, gap) << "\n";
    }
    for (const auto& o : symbolic->outside) {
        report << "          outside: `" << format_path(o.witness) << "` is in "
               << parts[o.aov].name << " but not in " << whole.source << "\n";
    }
    report << "          symbolic: " << (symbolic->partitions() ? "partition" : "NOT a partition")
           << "; energy in overlaps " << percent(energy.fraction(energy.overlap)) << ", gaps "
           << percent(energy.fraction(energy.gap)) << ", undecided "
           << percent(energy.fraction(energy.ambiguous)) << "\n";
    print_heaviest_gaps(report, energy, log, 3, "          ");
    report << "          numeric: max absolute error " << energy.sum.max_absolute_error
           << ", max relative error " << energy.sum.max_relative_error << " (tolerance "
           << tolerance << ")\n";
    std::string json_parts;
    for (const NamedExpression& part : parts) {
        json_parts += (json_parts.empty() ? "" : ", ") + json_string(part.name);
    }
    std::string witnesses;
    for (const auto& o : symbolic->overlaps) {
        witnesses +=
            (witnesses.empty() ? "" : ", ") + json_string("overlap: " + format_path(o.witness));
    }
    for (const Path& gap : symbolic->gaps) {
        witnesses += (witnesses.empty() ? "" : ", ") + json_string("gap: " + format_path(gap));
    }
    outcome.checks.push_back(
        "{\"name\": " + json_string(title) + ", \"ok\": " + (ok ? "true" : "false")
        + ", \"whole\": " + json_string(whole.source) + ", \"parts\": [" + json_parts
        + "], \"partition\": " + (symbolic->partitions() ? "true" : "false") + ", \"witnesses\": ["
        + witnesses + "], \"energy_overlap\": " + json_number(energy.fraction(energy.overlap))
        + ", \"energy_gap\": " + json_number(energy.fraction(energy.gap))
        + ", \"energy_undecided\": " + json_number(energy.fraction(energy.ambiguous))
        + ", \"heaviest_gaps\": " + heaviest_gaps_json(energy, log, 3)
        + ", \"max_absolute_error\": " + json_number(energy.sum.max_absolute_error)
        + ", \"max_relative_error\": " + json_number(energy.sum.max_relative_error) + "}");
    return ok;
}

std::vector<Diagnostic> write_text(const std::string& path, const std::string& text) {
    if (const std::optional<std::string> problem = output_path_problem(path)) {
        return {Diagnostic{Severity::Error, ErrorKind::BadFile, path + ": " + *problem, {}, {}}};
    }
    const fs::path temporary = temporary_output_path(path, ".partial");
    {
        std::ofstream out(temporary, std::ios::binary);
        out << text;
        if (!out) {
            return {
                Diagnostic{Severity::Error, ErrorKind::BadFile, path + ": cannot write", {}, {}}};
        }
    }
    if (const std::optional<std::string> why = move_into_place(temporary, path)) {
        return {Diagnostic{Severity::Error, ErrorKind::BadFile, path + ": " + *why, {}, {}}};
    }
    return {};
}

// A TOML basic string holding `text`.
std::string toml_string(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
        }
        out += c;
    }
    return out + "\"";
}

// The comp file the flags describe, so that flags and files share one reader and one set of
// checks. Errors then point into this text, which is printed with them.
std::optional<comp::CompFileRead> comp_from_flags(const RunArgs& args) {
    std::ostringstream toml;
    toml << "[check]\nremainder = " << (args.remainder ? "true" : "false")
         << "\nrequire_exact = " << (args.require_exact ? "true" : "false")
         << "\n[output]\nhalf = " << (args.half ? "true" : "false") << "\n";
    std::vector<NamedExpression> named;
    if (std::optional<std::vector<NamedExpression>> collected =
            collect_aovs(args.aov_file, layer_flag_values(args.layers))) {
        named = std::move(*collected);
    } else {
        return std::nullopt;
    }
    // --grade NAME={ knob = value, ... }: the value is a TOML inline table.
    std::map<std::string, std::string> grades;
    for (const std::string& grade : args.grades) {
        const std::size_t eq = grade.find('=');
        if (eq == std::string::npos) {
            std::cerr
                << program_name() << ": error: --grade " << grade
                << ": expected NAME={ knob = value, ... }, e.g. lighting={ exposure = 0.5 }\n";
            return std::nullopt;
        }
        grades[grade.substr(0, eq)] = grade.substr(eq + 1);
    }
    for (const NamedExpression& aov : named) {
        toml << "[[layer]]\nname = " << toml_string(aov.name)
             << "\nexpression = " << toml_string(aov.expression.source) << "\n";
        if (const auto it = grades.find(aov.name); it != grades.end()) {
            toml << "grade = " << it->second << "\n";
            grades.erase(it);
        }
    }
    if (!grades.empty()) {
        std::cerr << program_name() << ": error: --grade " << grades.begin()->first
                  << ": no layer of that name\n";
        return std::nullopt;
    }
    comp::CompFileRead read{toml.str(), comp::parse_comp_text("(flags)", toml.str(), ".")};
    return read;
}

int run(const RunArgs& args, const GlobalOptions& options) {
    const bool flags = args.comp_file.empty();
    if (flags && args.layers.empty() && args.aov_file.empty()) {
        std::cerr << program_name()
                  << ": error: run needs a comp file, or layers as --aov, --preset or --aov-file\n";
        return kExitUsage;
    }
    if (!flags && (!args.layers.empty() || !args.aov_file.empty() || !args.grades.empty())) {
        std::cerr << program_name() << ": error: the layers come from " << args.comp_file
                  << "; --aov, --preset, --aov-file and --grade are for a run without a file\n";
        return kExitUsage;
    }
    std::optional<comp::CompFileRead> from_flags;
    if (flags) {
        from_flags = comp_from_flags(args);
        if (!from_flags) {
            return kExitUsage;
        }
    }
    comp::CompFileRead file = flags ? std::move(*from_flags) : comp::read_comp_file(args.comp_file);
    if (!file.spec) {
        // An unreadable file has no line to point at: its message names it.
        const bool unreadable = file.spec.errors().front().kind == ErrorKind::BadFile;
        print_diagnostics(unreadable ? ""
                          : flags    ? "(flags)"
                                     : args.comp_file,
                          file.text, file.spec.errors());
        return kExitUsage;
    }
    print_diagnostics(flags ? "(flags)" : args.comp_file, file.text, file.spec.warnings());
    comp::CompSpec spec = std::move(file.spec).value();
    // Flags win over the file: one comp file serves many renders.
    if (!args.log.empty()) {
        spec.log = args.log, spec.exr.clear();
    }
    if (!args.exr.empty()) {
        spec.exr = args.exr, spec.log.clear();
    }
    if (!args.output_directory.empty()) {
        spec.directory = args.output_directory;
    }
    if (!args.ocio.empty()) {
        spec.ocio_config = args.ocio;
    }
    if (spec.log.empty() && spec.exr.empty()) {
        std::cerr << program_name() << ": error: " << spec.path
                  << ": no input: set [input] log or exr, or pass --log or --exr\n";
        return kExitUsage;
    }
    if (!spec.log.empty() && !is_path_log_file(spec.log) && fs::exists(spec.log)) {
        std::cerr << program_name() << ": error: " << spec.log
                  << ": is not a path log (use [input] exr for EXRs)\n";
        return kExitUsage;
    }
    const bool from_log = !spec.log.empty();
    std::vector<RunLayer> layers;
    for (const comp::CompLayer& l : spec.layers) {
        if (from_log && !l.expression) {
            std::cerr << program_name() << ": error: " << spec.path << ": layer '" << l.name
                      << "' has no expression (or preset); a path log needs one per layer\n";
            return kExitUsage;
        }
        layers.push_back({l, l.expression ? l.expression->source : "", {}, {}, {}});
    }
    if (!from_log && (spec.remainder || !spec.identities.empty())) {
        std::cerr << program_name() << ": error: " << spec.path
                  << ": check.remainder and [[identity]] evaluate expressions, which needs a path "
                     "log; an EXR input only sums its layers\n";
        return kExitUsage;
    }
    if (spec.remainder) {
        std::vector<const Expression*> selected;
        for (const comp::CompLayer& l : spec.layers) {
            selected.push_back(&*l.expression);
        }
        Expected<Expression> remainder = comp::remainder_expression(spec.universe, selected);
        if (!remainder) {
            print_diagnostics("remainder", "", remainder.errors());
            return kExitUsage;
        }
        comp::CompLayer r;
        r.name = "remainder";
        r.description = "The beauty's light no other layer selects";
        r.expression = std::move(remainder).value();
        layers.push_back({r, r.expression->source, {}, {}, {}});
    }

    Expected<comp::ColourConfig> colour = comp::ColourConfig::load(spec.ocio_config);
    if (!colour) {
        print_diagnostics("", "", colour.errors());
        return kExitUsage;
    }
    // A bad display or view is found now, before the work.
    if (Expected<comp::Rgb8Image> probe =
            colour->to_display(comp::RgbImage(1, 1), spec.display, spec.view);
        !probe) {
        std::vector<Diagnostic> errors = probe.errors();
        for (Diagnostic& d : errors) {
            d.message = spec.path + ": [colour]: " + d.message;
        }
        print_diagnostics("", "", errors);
        return kExitUsage;
    }
    std::optional<Input> input = read_input(spec, file.text, layers, options);
    if (!input) {
        return kExitUsage;
    }
    std::optional<std::string> space =
        resolve_colour_space(input->colour_space, *colour, input->notes);
    if (!space) {
        return kExitUsage;
    }
    for (comp::RgbImage* image : [&] {
             std::vector<comp::RgbImage*> all{&input->image.beauty};
             for (RunLayer& l : layers) {
                 all.push_back(&l.image);
             }
             return all;
         }()) {
        Expected<bool> converted = colour->to_working(*image, *space);
        if (!converted) {
            print_diagnostics(spec.path, "", converted.errors());
            return kExitUsage;
        }
    }

    Outcome outcome;
    std::ostringstream& report = outcome.report;
    report << "comp " << spec.path << "\n"
           << "input: " << (from_log ? spec.log : spec.exr) << " (" << input->image.beauty.width
           << "x" << input->image.beauty.height << ", " << *space << " -> "
           << colour->working_space() << ", OCIO " << colour->source() << ")\n";
    for (const std::string& note : input->notes) {
        report << "note: " << note << "\n";
    }
    report << "layers:\n";
    // Layers that cannot hold light in this render: a misspelt label is the usual reason.
    std::vector<std::ptrdiff_t> empty_layers;
    if (from_log) {
        std::vector<NamedExpression> named;
        for (const RunLayer& l : layers) {
            named.push_back({l.spec.name, *l.spec.expression});
        }
        Expected<std::vector<std::size_t>> empty =
            comp::aovs_empty_in(named, input->log->info.kinds, state_limit(options.max_states));
        if (!empty) {
            print_diagnostics(spec.path, "", empty.errors());
            return kExitUsage;
        }
        // An empty remainder is good news (the layers cover everything), not a warning.
        for (std::size_t i : *empty) {
            if (!(spec.remainder && i + 1 == layers.size())) {
                empty_layers.push_back(std::ptrdiff_t(i));
            }
        }
    }
    bool all_exact = true;
    const double beauty_luminance = [&] {
        double sum = 0;
        const comp::Rgb luma = colour->luma();
        for (std::size_t p = 0; p < input->image.beauty.pixel_count(); ++p) {
            const float* v = &input->image.beauty.rgb[3 * p];
            sum += luma[0] * v[0] + luma[1] * v[1] + luma[2] * v[2];
        }
        return sum;
    }();
    for (RunLayer& layer : layers) {
        // What is known of the layer, joined by commas: certification, share, grade, emptiness.
        std::vector<std::string> facts;
        if (layer.certified) {
            const LogAov& c = *layer.certified;
            all_exact = all_exact && c.exact();
            facts.push_back(
                c.exact() ? "exact"
                          : "ambiguous: "
                                + percent(c.ambiguous_luminance
                                          / std::max(1e-30, c.luminance + c.ambiguous_luminance))
                                + " of the layer");
            const double share =
                beauty_luminance > 0
                    ? c.luminance / std::max(1, input->log->info.samples()) / beauty_luminance
                    : 0;
            facts.push_back(percent(share) + " of the beauty");
        }
        if (!layer.spec.grade.is_identity()) {
            facts.push_back("graded");
        }
        const bool empty = std::find(empty_layers.begin(), empty_layers.end(), &layer - &layers[0])
                           != empty_layers.end();
        if (empty) {
            facts.push_back("EMPTY: no path of this render's vertex kinds matches it");
        }
        std::string joined;
        for (const std::string& fact : facts) {
            joined += (joined.empty() ? "" : ", ") + fact;
        }
        report << "  " << std::left << std::setw(20) << layer.spec.name << " " << joined << "\n";
        if (!layer.expression.empty()) {
            report << "  " << std::string(20, ' ') << " = " << layer.expression << "\n";
        }
        std::string json = "{\"name\": " + json_string(layer.spec.name)
                           + ", \"expression\": " + json_string(layer.expression)
                           + ", \"description\": " + json_string(layer.spec.description)
                           + ", \"graded\": " + (layer.spec.grade.is_identity() ? "false" : "true")
                           + ", \"empty\": " + (empty ? "true" : "false");
        if (layer.certified) {
            json += std::string(", \"exact\": ") + (layer.certified->exact() ? "true" : "false")
                    + ", \"ambiguous_keys\": " + std::to_string(layer.certified->ambiguous_keys);
        }
        outcome.layers.push_back(json + "}");
    }
    for (std::size_t i : empty_layers) {
        std::cerr << program_name() << ": warning: layer '" << layers[i].spec.name
                  << "' is black: no path this render holds matches " << layers[i].expression
                  << " (a label or event the scene lacks? 'lpe-comp info LOG' lists the vertex "
                     "kinds)\n";
    }
    if (spec.require_exact && !all_exact) {
        std::cout << report.str();
        std::cerr << program_name()
                  << ": error: check.require_exact: some layers are ambiguous "
                     "in this log; render with a larger --log-prefix\n";
        return kExitFailure;
    }

    // Checks, on the ungraded layers: the back-to-beauty sum, then the file's identities.
    report << "checks:\n";
    if (from_log && spec.partition) {
        std::vector<NamedExpression> parts;
        for (const RunLayer& l : layers) {
            parts.push_back({l.spec.name, *l.spec.expression});
        }
        outcome.passed &= check_over_log(
            *input->log, "back to beauty: the layers partition " + spec.universe.source, parts,
            spec.universe, spec.tolerance, state_limit(options.max_states), outcome);
    }
    if (from_log) {
        for (const comp::CompIdentity& identity : spec.identities) {
            std::vector<NamedExpression> named;
            for (const std::string& part : identity.parts) {
                for (const RunLayer& l : layers) {
                    if (l.spec.name == part) {
                        named.push_back({l.spec.name, *l.spec.expression});
                    }
                }
            }
            outcome.passed &=
                check_over_log(*input->log, identity.name, named, identity.whole, spec.tolerance,
                               state_limit(options.max_states), outcome);
        }
    }
    std::vector<const comp::RgbImage*> ungraded;
    for (const RunLayer& l : layers) {
        ungraded.push_back(&l.image);
    }
    // In the working space too: a conversion must not break the sum (OCIO's matrices are linear).
    comp::SumCheck sum = comp::check_sum(ungraded, input->image.beauty);
    if (!from_log) {
        // The pixel in the file's own coordinates (EXR's, y down), not the data window's.
        sum.worst_x += input->image.frame.x0, sum.worst_y += input->image.frame.y0;
    }
    if (spec.partition) {
        const bool sum_ok = sum.within(spec.tolerance);
        outcome.passed &= sum_ok;
        outcome.checks.push_back(
            "{\"name\": \"pixels sum to the beauty\", \"ok\": "
            + std::string(sum_ok ? "true" : "false") + ", \"max_absolute_error\": "
            + json_number(sum.max_absolute_error) + ", \"max_relative_error\": "
            + json_number(sum.max_relative_error) + ", \"worst_pixel\": ["
            + std::to_string(sum.worst_x) + ", " + std::to_string(sum.worst_y) + "]}");
        report << (sum_ok ? "  ok      " : "  FAILED  ")
               << "the layers' pixels sum to the beauty in " << colour->working_space()
               << ": max absolute error " << sum.max_absolute_error << ", max relative error "
               << sum.max_relative_error << " at pixel (" << sum.worst_x << ", " << sum.worst_y
               << ")\n";
    } else {
        report << "  (the layers are a gallery, not a partition: no back-to-beauty check)\n";
    }

    // Grade and recombine.
    std::vector<const comp::RgbImage*> graded;
    for (RunLayer& l : layers) {
        l.graded = l.image;
        comp::apply_grade(l.spec.grade, colour->luma(), l.graded);
        graded.push_back(&l.graded);
    }
    const int width = input->image.beauty.width, height = input->image.beauty.height;
    const comp::RgbImage comp_image = comp::recombine(graded, width, height);

    // Everything is known: write.
    std::error_code ec;
    fs::create_directories(spec.directory, ec);
    if (ec) {
        std::cerr << program_name() << ": error: " << spec.directory
                  << ": cannot create the output folder: " << ec.message() << "\n";
        return kExitFailure;
    }
    const fs::path out(spec.directory);
    std::vector<Diagnostic> errors;
    auto append = [&](std::vector<Diagnostic> more) {
        errors.insert(errors.end(), more.begin(), more.end());
    };
    comp::LayersImage layers_exr = input->image;
    layers_exr.layers.clear();
    layers_exr.skipped.clear();
    layers_exr.colour_space = colour->working_space();
    for (const RunLayer& l : layers) {
        layers_exr.layers.push_back({l.spec.name, l.expression, l.image, l.spec.description});
    }
    if (spec.partition) {
        layers_exr.layers.push_back(
            {"check_error", "", sum.error, "the layers' sum minus the beauty"});
    }
    // Each EXR with its own progress line, as the writes are most of a big run.
    auto write_exr = [&](const std::string& path, const comp::LayersImage& image) {
        std::vector<Diagnostic> failures;
        {
            ProgressLine line("writing " + path, options.progress);  // ended before errors
            failures = comp::write_layers_exr(path, image, spec.half, line.callback());
        }
        append(std::move(failures));
    };
    write_exr((out / spec.layers_file).string(), layers_exr);
    comp::LayersImage comp_exr = layers_exr;
    comp_exr.beauty = comp_image;
    comp_exr.layers.clear();
    for (const RunLayer& l : layers) {
        comp_exr.layers.push_back({l.spec.name, l.expression, l.graded, l.spec.description});
    }
    comp_exr.attributes.push_back("lpe:comp=" + spec.path);
    std::vector<std::string> written{(out / spec.layers_file).string()};
    if (!spec.comp_file.empty()) {
        write_exr((out / spec.comp_file).string(), comp_exr);
        written.push_back((out / spec.comp_file).string());
    }
    if (!args.no_pictures && (!spec.previews.empty() || !spec.contact_sheet.empty())) {
        std::vector<comp::ContactTile> tiles;
        auto picture = [&](const std::string& name, const std::string& caption,
                           const std::string& description, const comp::RgbImage& image) {
            // An EXR's previews show its display window, as Nuke does; a log's show the window
            // it was rendered for, as they always have.
            Expected<comp::Rgb8Image> display = colour->to_display(
                from_log ? image : comp::in_display_window(image, input->image.frame), spec.display,
                spec.view);
            if (!display) {
                append(display.errors());
                return;
            }
            if (!spec.previews.empty()) {
                fs::create_directories(out / spec.previews, ec);
                const std::string path = (out / spec.previews / (name + ".png")).string();
                append(comp::write_png(path, *display));
                written.push_back(path);
            }
            tiles.push_back({name, caption, std::move(display).value(), description});
        };
        picture("beauty", "C.*", "The render", input->image.beauty);
        if (!spec.comp_file.empty()) {
            picture("comp", "sum of the graded layers", "The recombined comp", comp_image);
        }
        for (const RunLayer& l : layers) {
            picture(l.spec.name, l.expression, l.spec.description, l.graded);
        }
        if (!spec.contact_sheet.empty()) {
            Expected<comp::Rgb8Image> sheet = comp::contact_sheet(tiles);
            if (!sheet) {
                append(sheet.errors());
            } else {
                const std::string path = (out / spec.contact_sheet).string();
                append(comp::write_png(path, *sheet));
                written.push_back(path);
            }
        }
    }
    report << "result: "
           << (!outcome.passed  ? "a check FAILED"
               : spec.partition ? "the comp adds back up to the beauty"
                                : "every check passed")
           << "\nwritten:\n";
    for (const std::string& w : written) {
        report << "  " << w << "\n";
    }
    if (!spec.report.empty()) {
        append(write_text((out / spec.report).string(), report.str()));
    }
    if (options.json) {
        std::cout << "{\"comp\": " << json_string(spec.path)
                  << ", \"input\": " << json_string(from_log ? spec.log : spec.exr)
                  << ", \"passed\": " << (outcome.passed ? "true" : "false") << ", \"layers\": [";
        for (std::size_t i = 0; i < outcome.layers.size(); ++i) {
            std::cout << (i ? ", " : "") << outcome.layers[i];
        }
        std::cout << "], \"checks\": [";
        for (std::size_t i = 0; i < outcome.checks.size(); ++i) {
            std::cout << (i ? ", " : "") << outcome.checks[i];
        }
        std::cout << "], \"written\": [";
        for (std::size_t i = 0; i < written.size(); ++i) {
            std::cout << (i ? ", " : "") << json_string(written[i]);
        }
        std::cout << "]}\n";
    } else {
        std::cout << report.str();
    }
    if (!errors.empty()) {
        print_diagnostics("", "", errors);
        return kExitFailure;
    }
    return outcome.passed ? kExitSuccess : kExitFailure;
}

}  // namespace

void add_run_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<RunArgs>();
    CLI::App* sub = app.add_subcommand(
        "run", "Run a comp file: layers, grades, recombine, previews and the back-to-beauty check");
    sub->add_option("comp", args->comp_file, "The comp file (TOML; see docs/guide/comp_file.md)");
    add_layer_flags(*sub, args->layers,
                    "Without a comp file: a layer, NAME=EXPR or a preset name (repeatable)",
                    "Without a comp file: a preset layer (repeatable)");
    sub->add_option("--aov-file", args->aov_file, "Without a comp file: layers from an AOV file");
    sub->add_option("--grade", args->grades,
                    "Without a comp file: NAME={ exposure = 0.5, gain = [1, 0.9, 0.8] } "
                    "(a TOML inline table; repeatable)");
    sub->add_flag("--remainder", args->remainder, "Without a comp file: add the remainder layer");
    sub->add_flag("--require-exact", args->require_exact,
                  "Without a comp file: fail when a layer is not certified exact");
    sub->add_flag("--half", args->half, "Without a comp file: write half-float EXRs");
    sub->add_option("--log", args->log, "The path log to use instead of the file's [input]");
    sub->add_option("--exr", args->exr, "A layers EXR to use instead of the file's [input]");
    sub->add_option("-o,--output-dir", args->output_directory,
                    "Where to write, instead of the file's [output] directory");
    sub->add_option("--ocio", args->ocio, "The OCIO config, instead of the file's or $OCIO");
    sub->add_flag("--no-pictures", args->no_pictures, "Skip the PNG previews and contact sheet");
    sub->footer("Exit status: 0 when every check passes, 1 when one fails, 2 on bad input.");
    sub->callback([args, &options, &exit_code] { exit_code = run(*args, options); });
}

}  // namespace lpe::app
