# Warnings are errors-in-waiting: keep the build clean with them on.
add_compile_options(-Wall -Wextra -Wpedantic)

# The sanitizer preset sets LIVGM_SANITIZE; it applies to every target and to the link.
if(LIVGM_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
