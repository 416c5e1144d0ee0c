covariant_add_library(covariant_scenes scenes
  src/scene.cpp
  src/scene_loader.cpp)
target_link_libraries(covariant_scenes PUBLIC covariant_geometry PRIVATE nlohmann_json::nlohmann_json)
