# Golden error messages for invalid expressions.
lpe_add_gtest(diagnostics_test SOURCES diagnostics_test.cpp LIBS lpe::lpe LABELS diagnostics)
