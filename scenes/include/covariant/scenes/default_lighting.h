#pragma once

#include <covariant/scenes/scene.h>

#include <string>

namespace covariant {

// A scene without lights and emissive materials would render black: the scene file loader and the
// Python module light it with a uniform grey environment of kDefaultEnvironmentRadiance instead,
// and add the note "WHERE: the scene has no lights, so it is lit by ..." to its notes. True if it
// did; a scene with any light or emitter is left as it is.
bool lightIfUnlit(Scene& scene, const std::string& where);

}  // namespace covariant
