// Compile time of every preset expression, one benchmark each, with the size of its DFA.
#include "lpe/automaton.h"
#include "lpe/presets.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

namespace {

// Parses and compiles one preset per iteration; counters give the minimised DFA's size.
void bm_compile_preset(benchmark::State& state, const lpe::Preset* preset) {
    std::size_t states = 0;
    std::size_t classes = 0;
    for (auto _ : state) {
        lpe::Expected<lpe::CompiledExpression> compiled =
            lpe::CompiledExpression::compile(preset->expression);
        if (!compiled) {
            state.SkipWithError(("does not compile: " + std::string(preset->expression)).c_str());
            return;
        }
        states = compiled->dfa().state_count();
        classes = compiled->classes().size();
        benchmark::DoNotOptimize(compiled);
    }
    state.counters["states"] = double(states);
    state.counters["classes"] = double(classes);
    state.SetLabel(std::string(preset->expression));
}

// Compiles the whole preset table per iteration, as lpe-comp does for `--aov all`.
void bm_compile_all_presets(benchmark::State& state) {
    std::size_t states = 0;
    for (auto _ : state) {
        states = 0;
        for (const lpe::Preset& preset : lpe::presets()) {
            lpe::Expected<lpe::CompiledExpression> compiled =
                lpe::CompiledExpression::compile(preset.expression);
            if (!compiled) {
                state.SkipWithError(("does not compile: " + std::string(preset.name)).c_str());
                return;
            }
            states += compiled->dfa().state_count();
            benchmark::DoNotOptimize(compiled);
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * lpe::presets().size()));
    state.counters["presets"] = double(lpe::presets().size());
    state.counters["states"] = double(states);
}

// Registers one benchmark per preset, named compile/<preset>, before main() runs.
bool register_benchmarks() {
    for (const lpe::Preset& preset : lpe::presets()) {
        benchmark::RegisterBenchmark(("compile/" + std::string(preset.name)).c_str(),
                                     bm_compile_preset, &preset)
            ->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark("compile_all_presets", bm_compile_all_presets)
        ->Unit(benchmark::kMicrosecond);
    return true;
}

[[maybe_unused]] const bool registered = register_benchmarks();

}  // namespace
