// Names of the sample patterns, as flags and headers spell them.
#include "render/sampler.h"

namespace lpe::render {

bool parse_sampler(const std::string& name, SamplerKind& out) {
    if (name == "sobol") {
        out = SamplerKind::Sobol;
        return true;
    }
    if (name == "independent") {
        out = SamplerKind::Independent;
        return true;
    }
    return false;
}

const char* sampler_name(SamplerKind kind) {
    return kind == SamplerKind::Sobol ? "sobol" : "independent";
}

}  // namespace lpe::render
