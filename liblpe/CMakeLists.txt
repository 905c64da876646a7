# liblpe: the language (parser, automata, analysis, presets) and signature storage.
add_library(lpe
    src/alphabet.cpp
    src/analysis.cpp
    src/check.cpp
    src/compile.cpp
    src/compiled_expression.cpp
    src/diagnostic.cpp
    src/dfa.cpp
    src/expression.cpp
    src/letter_classes.cpp
    src/lexer.cpp
    src/log_precision.cpp
    src/method_limits.cpp
    src/output_file.cpp
    src/nfa.cpp
    src/parser.cpp
    src/path_key.cpp
    src/path_key_cache.cpp
    src/path_log.cpp
    src/path_log_bands.cpp
    src/path_log_eval.cpp
    src/path_log_io.cpp
    src/path_log_sections.cpp
    src/path_log_tables.cpp
    src/path_notation.cpp
    src/presets.cpp
    src/trie.cpp
)
add_library(lpe::lpe ALIAS lpe)
target_include_directories(lpe PUBLIC include PRIVATE src)
# The path log: zstd compresses its sections (format v2), zlib checksums them and inflates
# version-1 logs, oneTBB compresses and decodes its bands in parallel and evaluates expressions
# over its pixel rows.
find_package(ZLIB REQUIRED)
target_link_libraries(lpe PRIVATE lpe_warnings ZLIB::ZLIB zstd::libzstd_shared TBB::tbb
    Threads::Threads)
