covariant_add_library(covariant_renderer renderer
  src/embree_scene.cpp
  src/instance_transforms.cpp
  src/camera.cpp
  src/shading_context.cpp
  src/shading_registry.cpp
  src/shading_world.cpp
  src/renderer.cpp
  src/image_output.cpp
  src/scene_info.cpp
  src/output_file.cpp
  src/run_stats.cpp)
target_link_libraries(covariant_renderer
  PUBLIC covariant_scenes glm::glm
  PRIVATE embree TBB::tbb PkgConfig::OpenImageIO nlohmann_json::nlohmann_json)

# The umbrella target a host application links.
add_library(covariant INTERFACE)
add_library(covariant::covariant ALIAS covariant)
target_link_libraries(covariant INTERFACE covariant_renderer covariant_scenes covariant_geometry)
install(TARGETS covariant EXPORT covariantTargets)

add_executable(covariant_cli
  app/main.cpp
  app/progress_bar.cpp
  app/command_render.cpp
  app/command_info.cpp)
set_target_properties(covariant_cli PROPERTIES OUTPUT_NAME covariant RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(covariant_cli PRIVATE covariant_renderer CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb covariant_warnings)
install(TARGETS covariant_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
