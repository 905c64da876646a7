# Warning flags shared by every target of the project, as one INTERFACE target.
add_library(lpe_warnings INTERFACE)
target_compile_options(lpe_warnings INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic)
if(LPE_WERROR)
    target_compile_options(lpe_warnings INTERFACE -Werror)
endif()
