# One place for the project's compiler warnings; every Mien target calls mien_warnings().
function(mien_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()
