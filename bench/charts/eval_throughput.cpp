// Times what lpe-comp eval does with a path log, phase by phase (read, compile, evaluate), and a
// plain memcpy of the same bytes, so the evaluation's rate can be quoted against memory's.
//
//   eval_throughput LOG.lpl AOV_FILE [--count N] [--repeat R]
//
// AOV_FILE holds one `NAME = EXPR` per line (`#` starts a comment), as lpe-comp's --aov-file;
// the first N are used (default all). Prints one JSON object on stdout. Run by
// bench/charts/run.sh; see bench/charts/README.md for what each field means.
#include "lpe/automaton.h"
#include "lpe/diagnostic.h"
#include "lpe/path_log.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Options {
    std::string log;
    std::string aov_file;
    std::size_t count = 0;  // 0: every expression of the file
    int repeat = 3;
};

struct NamedSource {
    std::string name;
    std::string expression;
};

std::string trim(const std::string& s) {
    const std::size_t begin = s.find_first_not_of(" \t\r");
    if (begin == std::string::npos) {
        return "";
    }
    const std::size_t end = s.find_last_not_of(" \t\r");
    return s.substr(begin, end - begin + 1);
}

// `NAME = EXPR` lines; blank lines and `#` comments are skipped (LPE has no `#`).
std::vector<NamedSource> read_aovs(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        std::cerr << "eval_throughput: error: cannot open " << path << "\n";
        std::exit(1);
    }
    std::vector<NamedSource> aovs;
    std::string line;
    while (std::getline(in, line)) {
        line = trim(line.substr(0, line.find('#')));
        if (line.empty()) {
            continue;
        }
        const std::size_t eq = line.find('=');
        if (eq == std::string::npos) {
            std::cerr << "eval_throughput: error: " << path << ": expected NAME = EXPR: " << line
                      << "\n";
            std::exit(1);
        }
        aovs.push_back({trim(line.substr(0, eq)), trim(line.substr(eq + 1))});
    }
    return aovs;
}

Options parse_options(int argc, char** argv) {
    Options o;
    std::vector<std::string> positional;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if ((arg == "--count" || arg == "--repeat") && i + 1 < argc) {
            const long value = std::strtol(argv[++i], nullptr, 10);
            if (arg == "--count") {
                o.count = std::size_t(std::max(value, 0L));
            } else {
                o.repeat = int(std::max(value, 1L));
            }
        } else {
            positional.push_back(arg);
        }
    }
    if (positional.size() != 2) {
        std::cerr << "usage: eval_throughput LOG.lpl AOV_FILE [--count N] [--repeat R]\n";
        std::exit(2);
    }
    o.log = positional[0];
    o.aov_file = positional[1];
    return o;
}

// Best-of-R time of one memcpy of `bytes` bytes between two buffers that are already touched:
// what the hardware does at best, the yardstick for a pass that reads the log once.
double memcpy_seconds(std::size_t bytes, int repeat) {
    std::vector<unsigned char> from(bytes, 1);
    std::vector<unsigned char> to(bytes, 0);
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        from[std::size_t(r) % bytes] = static_cast<unsigned char>(r);
        const Clock::time_point start = Clock::now();
        std::memcpy(to.data(), from.data(), bytes);
        best = std::min(best, seconds_since(start));
        // Read the copy back, so the compiler cannot drop it.
        if (to[std::size_t(r) % bytes] != from[std::size_t(r) % bytes]) {
            std::abort();
        }
    }
    return best;
}

std::size_t file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    return in ? std::size_t(in.tellg()) : 0;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse_options(argc, argv);
    std::vector<NamedSource> aovs = read_aovs(o.aov_file);
    if (o.count > 0) {
        if (o.count > aovs.size()) {
            std::cerr << "eval_throughput: error: --count " << o.count << " but " << o.aov_file
                      << " has " << aovs.size() << " expressions\n";
            return 1;
        }
        aovs.resize(o.count);
    }
    const std::size_t bytes = file_bytes(o.log);

    // Read R times, keeping the fastest: the first read may come from disk, later ones from the
    // page cache, as when an artist evaluates the same log again.
    double read_seconds = 1e300;
    lpe::PathLog log;
    for (int r = 0; r < o.repeat; ++r) {
        const Clock::time_point start = Clock::now();
        lpe::Expected<lpe::PathLog> read = lpe::read_path_log(o.log);
        const double seconds = seconds_since(start);
        if (!read) {
            std::cerr << "eval_throughput: error: " << o.log << ": "
                      << (read.errors().empty() ? "unreadable" : read.errors()[0].message) << "\n";
            return 1;
        }
        read_seconds = std::min(read_seconds, seconds);
        if (r + 1 == o.repeat) {
            log = std::move(*read);
        }
    }
    // What evaluate_log walks: the entries (key id and RGB) and the pixel offsets.
    const std::size_t memory_bytes = log.entry_keys.size() * sizeof(std::uint32_t)
                                     + log.entry_values.size() * sizeof(lpe::LogValue)
                                     + log.offsets.size() * sizeof(std::uint64_t);

    // Compile every expression, R times (best of R: a short phase on a busy machine is easily
    // preempted).
    double compile_seconds = 1e300;
    std::vector<lpe::CompiledExpression> compiled;
    for (int r = 0; r < o.repeat; ++r) {
        compiled.clear();
        const Clock::time_point start = Clock::now();
        for (const NamedSource& aov : aovs) {
            lpe::Expected<lpe::CompiledExpression> c =
                lpe::CompiledExpression::compile(aov.expression);
            if (!c) {
                std::cerr << "eval_throughput: error: " << aov.name << " = " << aov.expression
                          << ": " << c.errors()[0].message << "\n";
                return 1;
            }
            compiled.push_back(std::move(*c));
        }
        compile_seconds = std::min(compile_seconds, seconds_since(start));
    }

    // Every expression over the whole log, as lpe-comp eval does it (one evaluate_log for all).
    std::vector<const lpe::CompiledExpression*> pointers;
    for (const lpe::CompiledExpression& c : compiled) {
        pointers.push_back(&c);
    }
    double evaluate_seconds = 1e300;
    double checksum = 0;
    for (int r = 0; r < o.repeat; ++r) {
        const Clock::time_point start = Clock::now();
        double sum = 0;
        for (const lpe::LogAov& aov : lpe::evaluate_log(log, pointers)) {
            sum += aov.luminance;
        }
        evaluate_seconds = std::min(evaluate_seconds, seconds_since(start));
        checksum = sum;
    }

    const double memcpy_file = memcpy_seconds(bytes, std::max(o.repeat, 5));
    const double memcpy_memory = memcpy_seconds(memory_bytes, std::max(o.repeat, 5));

    std::ostringstream json;
    json.precision(6);
    json << "{\"log\": \"" << o.log << "\", \"expressions\": " << compiled.size()
         << ", \"pixels\": " << log.info.window_pixels()
         << ", \"entries\": " << log.entry_keys.size() << ", \"keys\": " << log.keys.size()
         << ", \"file_bytes\": " << bytes << ", \"memory_bytes\": " << memory_bytes
         << ", \"read_seconds\": " << read_seconds << ", \"compile_seconds\": " << compile_seconds
         << ", \"evaluate_seconds\": " << evaluate_seconds
         << ", \"memcpy_file_bytes_seconds\": " << memcpy_file
         << ", \"memcpy_memory_bytes_seconds\": " << memcpy_memory << ", \"repeat\": " << o.repeat
         << ", \"luminance_checksum\": " << checksum << "}\n";
    std::cout << json.str();
    return 0;
}
