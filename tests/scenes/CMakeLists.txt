covariant_add_test(scenes_test
  scene_loader_test.cpp
  flatten_scene_test.cpp
  LIBS covariant_scenes)
