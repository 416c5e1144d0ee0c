covariant_add_test(scenes_test
  scene_loader_test.cpp
  scene_loader_limits_test.cpp
  scene_error_location_test.cpp
  flatten_scene_test.cpp
  gltf_loader_test.cpp
  nearest_name_test.cpp
  gltf_primitive_test.cpp
  gltf_color_test.cpp
  gltf_texture_test.cpp
  gltf_surface_test.cpp
  texture_scene_test.cpp
  png_check_test.cpp
  obj_reader_test.cpp
  input_file_test.cpp
  instance_grid_test.cpp
  scene_loader_streaming_test.cpp
  LIBS covariant_scenes nlohmann_json::nlohmann_json PkgConfig::OpenImageIO ZLIB::ZLIB)
