// localpass/app/scene_args.h — loading the scene named by SceneArgs (info_command.h).
#pragma once

#include "info_command.h"
#include "nusselt/scene/scene.h"

namespace nusselt::app {

// Validates the octree parameters, loads the scene with the scene options and prints its
// warnings on stderr. Throws nusselt::Error for bad input.
scene::Scene LoadSceneArgs(const SceneArgs& args);

}  // namespace nusselt::app
