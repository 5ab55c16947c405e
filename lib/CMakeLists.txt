find_package(spdlog REQUIRED)

add_library(cellpotts
  io/logging.cpp
  io/progress.cpp)
add_library(cellpotts::cellpotts ALIAS cellpotts)
set_target_properties(cellpotts PROPERTIES EXPORT_NAME cellpotts POSITION_INDEPENDENT_CODE ON)
cellpotts_configure_target(cellpotts)
target_link_libraries(cellpotts PUBLIC cellpotts::core spdlog::spdlog)
