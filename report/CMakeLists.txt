# What the runs report: validate's HTML page and its pictures, the render statistics and the
# scene description as JSON.
covariant_add_library(covariant_report report
  src/validation_page.cpp
  src/report_images.cpp
  src/run_stats.cpp
  src/info_report.cpp
  src/validate_run.cpp
  src/render_run.cpp
  src/file_sha256.cpp)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the scene in validate's reports
target_link_libraries(covariant_report
  PUBLIC covariant_renderer covariant_cluster
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb PkgConfig::OpenImageIO OpenSSL::Crypto)
