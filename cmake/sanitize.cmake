# AddressSanitizer and UndefinedBehaviorSanitizer for the whole build when LPE_SANITIZE is on.
if(LPE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()
