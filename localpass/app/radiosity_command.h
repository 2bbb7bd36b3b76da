// localpass/app/radiosity_command.h — `nusselt radiosity` (declared with `nusselt info` in
// info_command.h, which documents both).
#pragma once

#include "info_command.h"
