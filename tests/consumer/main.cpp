// A host application: loads a scene, renders it small with the library, and checks the result.
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/scenes/scene_loader.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const covariant::Scene scene = covariant::loadScene(argv[1]);
  covariant::RenderSettings settings;
  settings.width = 48;
  settings.height = 36;
  settings.aovs = covariant::kAovInstance;
  covariant::Renderer renderer(scene, settings);
  const covariant::ShadingRegistry registry = covariant::ShadingRegistry::builtIn();
  const covariant::Image image = renderer.render(*registry.find("world"));
  int hits = 0;
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      hits += image.at(x, y)[image.channelIndex("instance")] >= 0;
      sum += image.at(x, y)[0];
    }
  std::printf("consumer: %d of %d pixels hit, mean red %.4f\n", hits, image.width * image.height,
              sum / (image.width * image.height));
  return hits > 0 && sum > 0.0 ? 0 : 1;
}
