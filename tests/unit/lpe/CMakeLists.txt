# Unit tests of liblpe. One executable per source file.
set(LPE_UNIT_LIBS lpe::lpe)
lpe_add_gtest(alphabet_test SOURCES alphabet_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
lpe_add_gtest(parser_test SOURCES parser_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
lpe_add_gtest(analysis_test SOURCES analysis_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
lpe_add_gtest(automaton_test SOURCES automaton_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
lpe_add_gtest(path_notation_test SOURCES path_notation_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
lpe_add_gtest(trie_test SOURCES trie_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
lpe_add_gtest(match_table_test SOURCES match_table_test.cpp LIBS ${LPE_UNIT_LIBS} LABELS unit)
