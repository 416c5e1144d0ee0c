#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/scene_info.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "common_options.h"

namespace covariant {

void addInfoCommand(CLI::App& app, CommandAction& run) {
  auto* command =
      app.add_subcommand("info", "Print prototypes, instances, triangles and transform classes");
  auto scenePath = std::make_shared<std::string>();
  addSceneArgument(*command, *scenePath);
  auto gltfScene = std::make_shared<int>(-1);
  addGltfSceneOption(*command, *gltfScene);

  command->callback([&run, scenePath, gltfScene] {
    run = [scenePath, gltfScene] {
      const Scene scene =
          loadAnyScene(*scenePath, loadLimitsForAvailableMemory(), {*gltfScene, &std::cerr});
      const SceneInfo info = describeScene(scene);
      std::printf("scene                 %s\n", scenePath->c_str());
      std::printf("prototypes            %zu\n", info.prototypes);
      std::printf("instances             %zu\n", info.instances);
      std::printf("triangles unique      %zu\n", info.trianglesUnique);
      std::printf("triangles instanced   %zu\n", info.trianglesInstanced);
      std::printf("rigid                 %zu\n", info.rigid);
      std::printf("similarity            %zu\n", info.similarity);
      std::printf("anisotropic           %zu\n", info.anisotropic);
      std::printf("mirror (det < 0)      %zu\n", info.mirror);
      if (info.skippedDegenerate)
        std::printf("zero-area triangles   %zu (skipped)\n", info.skippedDegenerate);
      if (info.instances)
        std::printf("worst condition       %.6g (%s)\n", info.worstConditionNumber,
                    scene.describeInstance(info.worstConditionInstance).c_str());
      return 0;
    };
  });
}

}  // namespace covariant
