# trocar_warnings(<target>): the warning set every Trocar target compiles with.
# Third-party headers are included as SYSTEM so that their warnings do not count as ours.
function(trocar_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wno-missing-field-initializers)
  # Same results run to run and machine to machine: no fused multiply-add contraction.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  if(TROCAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
