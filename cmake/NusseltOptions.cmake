# Compiler settings for nusselt's own targets.
#
# nusselt_target_options(<target>) adds our warning set (errors when NUSSELT_WERROR is ON) and the
# floating-point rules the predicates' error bounds rely on: no contraction of a*b+c into an FMA
# the source did not ask for, and no -ffast-math (robust/ refuses to compile under it).
function(nusselt_target_options target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                             -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                             -ffp-contract=off)
    if(NUSSELT_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()
