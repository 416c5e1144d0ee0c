// The built-in shading variants, one line each, in the order `validate` reports them. Each line
// names the function that returns the variant's registry entry (its name, description,
// equations and expected relation to `world`), defined in the variant's own file in this folder;
// renderer/CMakeLists.txt compiles every file here. So a new variant is one file and one line.
// No include guard: shading_registry.cpp includes this list once per use of the macro.
COVARIANT_SHADING_VARIANT(worldShading)
COVARIANT_SHADING_VARIANT(adjointShading)
COVARIANT_SHADING_VARIANT(modelShading)
COVARIANT_SHADING_VARIANT(modelEuclideanShading)
COVARIANT_SHADING_VARIANT(tangentShading)
COVARIANT_SHADING_VARIANT(clipShading)
COVARIANT_SHADING_VARIANT(flattenedShading)
