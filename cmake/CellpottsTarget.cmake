# One function sets up every target of this project the same way.
include(GNUInstallDirs)

function(cellpotts_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CELLPOTTS_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()
