#pragma once

// transformProblem, the check every loader applies to instance matrices, is public: hosts that
// build scenes in code apply it too.
#include <covariant/scenes/scene_entries.h>
