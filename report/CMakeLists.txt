# What the runs report: validate's HTML page and its pictures, the render statistics and the
# scene description as JSON.
covariant_add_library(covariant_report report
  src/validation_page.cpp
  src/report_images.cpp
  src/run_stats.cpp
  src/info_report.cpp)
target_link_libraries(covariant_report
  PUBLIC covariant_renderer
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb PkgConfig::OpenImageIO)
